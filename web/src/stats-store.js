// The stats records of a job (SPEC section 7), by run and generation, whichever way they came
// (the event stream, GET .../stats, both at once): a record seen twice is kept once.
export class StatsStore {
  constructor() { this.byRun = new Map(); this.count = 0; }

  /** Adds a record; false when it is not one. */
  add(rec) {
    if (!rec || !Number.isInteger(rec.run) || !Number.isInteger(rec.generation)) return false;
    let recs = this.byRun.get(rec.run);
    if (!recs) { recs = []; this.byRun.set(rec.run, recs); }
    if (!recs[rec.generation - 1]) this.count++;
    recs[rec.generation - 1] = rec;
    return true;
  }

  /** Every record, in (run, generation) order. */
  all() {
    const out = [];
    for (const run of [...this.byRun.keys()].sort((a, b) => a - b)) for (const r of this.byRun.get(run)) if (r) out.push(r);
    return out;
  }

  lastOf(run) {
    const recs = this.byRun.get(run) || [];
    for (let i = recs.length - 1; i >= 0; i--) if (recs[i]) return recs[i];
    return null;
  }
}
