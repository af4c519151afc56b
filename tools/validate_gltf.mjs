// Run the Khronos glTF-Validator on GLB/glTF files in one process.
// Usage: node tools/validate_gltf.mjs FILE...   Prints one JSON report per line:
// {"file", "numErrors", "numWarnings", "numInfos", "numHints", "messages": [errors and warnings]}.
// Exit code: 0 when no file has an error or a warning, 1 otherwise, 2 on bad usage.
import { readFile } from "node:fs/promises";
import validator from "gltf-validator";

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error("usage: node tools/validate_gltf.mjs FILE...");
  process.exit(2);
}
let failed = false;
for (const file of files) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, { uri: file, maxIssues: 50 });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  failed ||= numErrors > 0 || numWarnings > 0;
  const serious = messages.filter((m) => m.severity <= 1);
  console.log(JSON.stringify({ file, numErrors, numWarnings, numInfos, numHints, messages: serious }));
}
process.exit(failed ? 1 : 0);
