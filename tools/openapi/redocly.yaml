# Lint rules for docs/openapi.yaml (`npm run lint`; CTest's openapi_lint): Redocly's
# recommended-strict set, where every warning is an error, with the exceptions below, each for a
# reason. openapi-typescript reads this file too when it generates the client's types.
extends:
  - recommended-strict
rules:
  # /{file} (the dashboard's files) and the fixed paths cannot clash in the daemon: it routes
  # /livez, /readyz, /metrics and /api/ first. Redocly sees /{file} and /livez as ambiguous.
  no-ambiguous-paths: off
  # StatusEvent and EndEvent, the data of the event stream's `status` and `end` events, are used
  # only from the `x-sse-events` extension (OpenAPI 3.1 cannot describe the events of a
  # text/event-stream body), which Redocly does not count. tests/blackbox/openapi_check_test.py
  # checks instead that every component is reachable from the paths, x-sse-events included.
  no-unused-components: off
