// Copy the three.js files the /viewer page loads from node_modules into the API package, so the
// service serves them itself (no CDN, nothing fetched at run time). `npm ci` runs this as the
// postinstall step, hence `make setup` does. The copies are not committed (.gitignore).
// Usage: node tools/viewer_assets.mjs [DEST]   (default services/api/src/motionapi/viewer_static/vendor)
import { copyFile, mkdir, rm } from "node:fs/promises";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const root = join(dirname(fileURLToPath(import.meta.url)), "..");
const three = join(root, "node_modules", "three");
const dest = process.argv[2] ?? join(root, "services/api/src/motionapi/viewer_static/vendor");
// Everything GLTFLoader and OrbitControls import, and the licence that must travel with them.
const files = {
  "three.module.js": "build/three.module.js",
  "three.core.js": "build/three.core.js",
  "addons/loaders/GLTFLoader.js": "examples/jsm/loaders/GLTFLoader.js",
  "addons/utils/BufferGeometryUtils.js": "examples/jsm/utils/BufferGeometryUtils.js",
  "addons/utils/SkeletonUtils.js": "examples/jsm/utils/SkeletonUtils.js",
  "addons/controls/OrbitControls.js": "examples/jsm/controls/OrbitControls.js",
  "LICENSE": "LICENSE",
};
await rm(dest, { recursive: true, force: true });
for (const [to, from] of Object.entries(files)) {
  await mkdir(dirname(join(dest, to)), { recursive: true });
  await copyFile(join(three, from), join(dest, to));
}
console.log(`viewer assets: ${Object.keys(files).length} three.js files -> ${dest}`);
