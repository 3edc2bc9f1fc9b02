// Validates glTF / GLB files with the Khronos glTF-Validator and prints each
// report's issue counts and first messages. Exit status: 0 when no file has
// errors, 1 when any does, 2 on bad usage or an unreadable file.
//   node validate.mjs FILE...
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const kShownMessages = 10;

async function validateFile(file) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 1000,
    // A .glb is self-contained; an external resource is an error worth seeing.
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri} not allowed`)),
  });
  const issues = report.issues;
  console.log(
    `${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
      `${issues.numInfos} infos, ${issues.numHints} hints`,
  );
  const severities = ['error', 'warning', 'info', 'hint'];
  for (const m of issues.messages.slice(0, kShownMessages)) {
    console.log(`  ${severities[m.severity] ?? m.severity} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  }
  if (issues.messages.length > kShownMessages)
    console.log(`  ... ${issues.messages.length - kShownMessages} more`);
  return issues.numErrors;
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE...');
  process.exit(2);
}
let failed = false;
for (const file of files) {
  try {
    if ((await validateFile(file)) > 0) failed = true;
  } catch (e) {
    console.error(`${file}: ${e.message}`);
    process.exit(2);
  }
}
process.exit(failed ? 1 : 0);
