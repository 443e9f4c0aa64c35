// Types for the dashboard's API client (api.js), derived from docs/openapi.yaml: `npm run
// typecheck` generates web/generated/openapi.d.ts from the spec (openapi-typescript) and checks
// api.js and the views that read its answers against it (tsc --checkJs). A call of a path or
// method the spec lacks, a path parameter, query parameter, header or body field it does not
// list, or a read of a response field it does not describe fails that check. Types only: no
// code comes from here.
import type { components, paths } from '../generated/openapi';

export type Schemas = components['schemas'];
export type ApiPath = keyof paths;
type Method = 'get' | 'put' | 'post' | 'delete' | 'patch';

/** The methods the spec gives path P ('get', 'post', ...). */
export type MethodOf<P extends ApiPath> = {
  [M in Method]-?: [NonNullable<paths[P][M]>] extends [never] ? never : M;
}[Method];

type Operation<P extends ApiPath, M extends MethodOf<P>> = NonNullable<paths[P][M]>;
type Parameters<P extends ApiPath, M extends MethodOf<P>> = Operation<P, M> extends {
  parameters: infer X;
}
  ? X
  : never;
// A member the spec leaves out is `?: never` in the generated types: no such member at all.
type Member<T, K extends string> = K extends keyof T
  ? [NonNullable<T[K]>] extends [never]
    ? never
    : NonNullable<T[K]>
  : never;

export type PathParams<P extends ApiPath, M extends MethodOf<P>> = Member<Parameters<P, M>, 'path'>;
export type Query<P extends ApiPath, M extends MethodOf<P>> = Member<Parameters<P, M>, 'query'>;
export type Headers<P extends ApiPath, M extends MethodOf<P>> = Member<Parameters<P, M>, 'header'>;
export type Body<P extends ApiPath, M extends MethodOf<P>> = Operation<P, M> extends {
  requestBody?: { content: { 'application/json': infer B } };
}
  ? B
  : never;

type Json<R> = R extends { content: { 'application/json': infer T } } ? T : null;
/** The JSON of the 2xx answers (null for a 204). */
export type Ok<P extends ApiPath, M extends MethodOf<P>> = Operation<P, M> extends {
  responses: infer R;
}
  ? { [K in keyof R]: K extends 200 | 201 | 204 ? Json<R[K]> : never }[keyof R]
  : never;

// Each member exists only when the spec has it for this operation: `params` (required when the
// path has parameters), `query`, `headers` (the spec's header parameters) and `body`.
type Slot<Name extends string, T, Required extends boolean = false> = [T] extends [never]
  ? { [K in Name]?: never }
  : Required extends true
    ? { [K in Name]: T }
    : { [K in Name]?: T };

export type CallOptions<P extends ApiPath, M extends MethodOf<P>> = Slot<
  'params',
  PathParams<P, M>,
  true
> &
  Slot<'query', Query<P, M>> &
  Slot<'headers', Headers<P, M>> &
  Slot<'body', Body<P, M>> & {
    /** Resolve with the fetch Response itself (CSV, event streams) instead of parsed JSON. */
    raw?: boolean;
    /** The Accept header (default application/json, or any type with `raw`). */
    accept?: string;
  };
