// A trace CSV (sim::write_trace) for the viewing tests: its header, its rows (arrays of
// strings, in file order) and col(name), the index of a column (`fail` when it has none).
import fs from "node:fs";

export function readTrace(path, fail) {
  const lines = fs.readFileSync(path, "utf8").trim().split("\n");
  const header = lines[0].split(",");
  const col = (name) => {
    const i = header.indexOf(name);
    if (i < 0) fail(`no column ${name} in the trace`);
    return i;
  };
  return { header, rows: lines.slice(1).map((l) => l.split(",")), col };
}
