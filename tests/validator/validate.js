// Validates each glTF or GLB file named on the command line with the Khronos glTF validator,
// printing one JSON line per file, in order: {"file", "errors", "codes"} — the number of
// errors (severity 0) and their issue codes — or {"file", "failed"} when the validator gave
// up. External buffers and images are read beside the file. Used by tests/src/gltf_validator.rs.
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

async function validate(file) {
    const bytes = new Uint8Array(fs.readFileSync(file));
    const external = (uri) =>
        new Promise((resolve, reject) => {
            fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (err, data) =>
                err ? reject(err.toString()) : resolve(new Uint8Array(data)));
        });
    try {
        const report = await validator.validateBytes(bytes, {
            uri: path.basename(file),
            maxIssues: 0,
            externalResourceFunction: external,
        });
        const errors = report.issues.messages.filter((m) => m.severity === 0);
        return { file, errors: report.issues.numErrors, codes: [...new Set(errors.map((m) => m.code))] };
    } catch (error) {
        return { file, failed: String(error) };
    }
}

(async () => {
    for (const file of process.argv.slice(2)) {
        console.log(JSON.stringify(await validate(file)));
    }
})();
