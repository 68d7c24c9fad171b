// Validates one glTF/GLB file with the Khronos glTF validator (npm
// package `gltf-validator`, found through NODE_PATH) and prints its
// summary as JSON: {"errors": N, "warnings": N, "messages": [...]}.
// Exit status 0 when the file could be validated, 2 when the package is
// missing, 1 on any other failure.
const fs = require("fs");

let validator;
try {
    validator = require("gltf-validator");
} catch (e) {
    console.error("gltf-validator not found (npm install gltf-validator; NODE_PATH=<folder>/node_modules)");
    process.exit(2);
}

const file = process.argv[2];
validator
    .validateBytes(new Uint8Array(fs.readFileSync(file)))
    .then((report) => {
        const issues = report.issues;
        const messages = issues.messages.filter((m) => m.severity <= 1).map((m) => `${m.code} ${m.pointer || ""}: ${m.message}`);
        console.log(JSON.stringify({ errors: issues.numErrors, warnings: issues.numWarnings, messages }));
    })
    .catch((e) => {
        console.error(`${file}: ${e}`);
        process.exit(1);
    });
