// A client generated from docs/openapi.yaml, against the real daemon: openapi-typescript turns
// the spec into types (generated/api.d.ts), openapi-fetch makes them a client, and this test
// (type-checked by tsc against those types) submits a job to `alad serve`, waits for it, reads
// its best genome and lives it again.
//
//   ALAD=build/server/alad npm test      (in tools/openapi; CTest runs it as openapi_client)
import assert from "node:assert/strict";
import { spawn, type ChildProcess } from "node:child_process";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { after, before, test } from "node:test";

import createClient from "openapi-fetch";

import type { components, paths } from "../generated/api.js";

type Job = components["schemas"]["Job"];

const ALAD = process.env.ALAD;
const TOKEN = "client-test-token";
const JOB = { name: "client", runs: 2, seed: 3, ga: { population: 50, max_generations: 30 } };

let daemon: ChildProcess;
let workdir: string;
// A JSON client: answers as JSON and errors as problem details (routes that also answer CSV,
// `?format=csv`, are read as JSON here).
type Media = "application/json" | "application/problem+json";
let client: ReturnType<typeof createClient<paths, Media>>;

// Starts alad serve on any free port; resolves with the port its log announces.
function startDaemon(): Promise<number> {
  return new Promise((resolve, reject) => {
    const env = { ...process.env, ALA_TOKEN: TOKEN };
    daemon = spawn(ALAD!, ["serve", "--db", join(workdir, "ala.db"), "--port", "0",
                           "--threads", "2", "--checkpoint-seconds", "0"],
                   { env, stdio: ["ignore", "ignore", "pipe"] });
    let log = "";
    daemon.stderr!.on("data", (chunk: Buffer) => {
      log += chunk.toString();
      const m = /listening on http:\/\/127\.0\.0\.1:(\d+)/.exec(log);
      if (m) resolve(Number(m[1]));
    });
    daemon.on("exit", (code) => reject(new Error(`alad exited with ${code}:\n${log}`)));
    setTimeout(() => reject(new Error(`alad did not start:\n${log}`)), 15000).unref();
  });
}

async function until<T>(what: string, probe: () => Promise<T | undefined>, ms = 60000): Promise<T> {
  const deadline = Date.now() + ms;
  for (;;) {
    const value = await probe();
    if (value !== undefined) return value;
    if (Date.now() > deadline) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 50));
  }
}

before(async () => {
  assert.ok(ALAD, "set ALAD to the alad binary");
  workdir = mkdtempSync(join(tmpdir(), "ala-client-"));
  const port = await startDaemon();
  client = createClient<paths, Media>({
    baseUrl: `http://127.0.0.1:${port}`,
    headers: { Authorization: `Bearer ${TOKEN}` },
  });
  await until("readiness", async () =>
    (await client.GET("/readyz")).response.status === 200 ? true : undefined);
});

after(async () => {
  if (daemon && daemon.exitCode === null) {
    const exited = new Promise((r) => daemon.once("exit", r));
    daemon.kill("SIGTERM");
    await exited;
  }
  if (workdir) rmSync(workdir, { recursive: true, force: true });
});

test("submits a job, waits for it and reads its best genome through the generated client",
     async () => {
  const submitted = await client.POST("/api/v1/jobs", {
    body: JOB,
    params: { header: { "Idempotency-Key": "client-test-1" } },
  });
  assert.equal(submitted.response.status, 201, JSON.stringify(submitted.error));
  const id = submitted.data!.id;
  assert.equal(submitted.response.headers.get("Location"), `/api/v1/jobs/${id}`);
  assert.equal(submitted.data!.config.ga.population, 50);
  assert.equal(submitted.data!.config.ga.tournament_size, 5);  // a default, filled in

  // The same key and body again: the original response replayed, nothing new.
  const replayed = await client.POST("/api/v1/jobs", {
    body: JOB,
    params: { header: { "Idempotency-Key": "client-test-1" } },
  });
  assert.equal(replayed.response.status, 201);
  assert.equal(replayed.response.headers.get("Idempotent-Replayed"), "true");
  assert.deepEqual(replayed.data, submitted.data);

  const done: Job = await until("the job to end", async () => {
    const { data } = await client.GET("/api/v1/jobs/{id}", { params: { path: { id } } });
    return data && ["completed", "cancelled", "failed"].includes(data.status) ? data : undefined;
  });
  assert.equal(done.status, "completed");
  assert.equal(done.runs.length, 2);
  for (const run of done.runs) {
    // A run ends when it solves, or at max_generations.
    if (run.solved) assert.ok(run.generation <= 30);
    else assert.equal(run.generation, 30);
  }

  const best = await client.GET("/api/v1/jobs/{id}/best", { params: { path: { id } } });
  assert.equal(best.response.status, 200, JSON.stringify(best.error));
  const genome = best.data!;
  assert.equal(genome.format, "ala-genome");
  assert.equal(genome.genes.length, 540);
  assert.equal(genome.job, id);
  assert.equal(genome.fitness, done.best);
  assert.equal(genome.run, done.best_run);

  const stats = await client.GET("/api/v1/jobs/{id}/stats", {
    params: { path: { id }, query: { run: genome.run, limit: 10000 } },
  });
  assert.equal(stats.data!.stats.length, done.runs[genome.run]!.generation);
  assert.equal(Math.max(...stats.data!.stats.map((s) => s.best)), genome.fitness);

  // The genome lives its recorded age again, in the job's world.
  const life = await client.POST("/api/v1/evaluate", { body: { genome, config: JOB } });
  assert.equal(life.response.status, 200, JSON.stringify(life.error));
  // One world and one episode: one life record (several lives would be {lives, mean_age, ...}).
  const record = life.data!;
  assert.ok("age" in record, JSON.stringify(record).slice(0, 200));
  assert.equal(record.age, genome.fitness);
  assert.equal(record.steps.length, record.age);

  // Errors come typed too.
  const missing = await client.GET("/api/v1/jobs/{id}/runs/{run}/best", {
    params: { path: { id, run: 99 } },
  });
  assert.equal(missing.response.status, 404);
  assert.equal(missing.error!.code, "not_found");
  assert.equal(missing.error!.field, "run");
});
