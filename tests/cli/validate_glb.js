// Runs the Khronos glTF validator (npm package gltf-validator) on .glb files; exit 1 on any error
// or warning. Used by enhance_cli_test, to which CMake passes TERRAINFO_GLTF_VALIDATOR: the folder
// holding node_modules/gltf-validator (src/report/web, after `npm ci` there: a devDependency).
const path = require('path');
const fs = require('fs');
const validator = require(path.join(process.env.TERRAINFO_GLTF_VALIDATOR, 'node_modules', 'gltf-validator'));
(async () => {
  let bad = 0;
  for (const f of process.argv.slice(2)) {
    const r = await validator.validateBytes(new Uint8Array(fs.readFileSync(f)));
    console.log(`${f}: ${r.issues.numErrors} errors, ${r.issues.numWarnings} warnings`);
    for (const m of r.issues.messages) if (m.severity <= 1) console.log(`  ${m.code}: ${m.message} ${m.pointer || ''}`);
    bad += r.issues.numErrors + r.issues.numWarnings;
  }
  process.exit(bad ? 1 : 0);
})();
