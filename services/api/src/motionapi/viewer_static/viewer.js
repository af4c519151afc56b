// The /viewer page: plays one or more GLB files of this service (motions, syntheses, scenes)
// with a timeline, play/pause and each character's ground path.
//
//   /viewer?src=/v1/motions/ID/glb&src=/v1/motions/OTHER/glb#key=API_KEY
//   /viewer?src=/v1/models/ID/synthesize&body={"knobs":{"speed":1.3}}#key=API_KEY
//
// The k-th `body` (JSON) is POSTed to the k-th `src`; a src without one is fetched with GET.
//
// The API key travels in the URL fragment, which browsers never send to a server (so it stays
// out of access logs, proxies and Referer headers); the page moves it to sessionStorage (this
// tab only) and removes it from the address bar at once. Without one, a 401 asks for it. The key
// is sent only to this page's own origin: a src on another host is refused.
//
// #viewer-state holds a JSON summary (status, characters, time, skinned bounds over time, paths)
// that the headless-browser test reads; it is cheap (written ten times a second, the first 64
// bounds samples kept).
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const KEY_STORAGE = "motionmodel.apiKey";
const SAMPLE_EVERY_S = 0.1; // wall-clock time between two bounds samples in #viewer-state
const MAX_SAMPLES = 64;
const PATH_HEIGHT_M = 0.005; // just above the grid, so the line is not z-fighting it

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const sources = params.getAll("src");
const bodies = params.getAll("body");
const state = {
  status: "loading",
  sources,
  characters: 0,
  names: [],
  duration: 0,
  fps: 0,
  time: 0,
  frames_rendered: 0,
  clock_s: 0, // wall-clock seconds of rendering
  samples: [],
  paths: [],
  error: null,
  location: "",
};

function publish() {
  state.location = location.pathname + location.search + location.hash;
  $("viewer-state").textContent = JSON.stringify(state);
}

function say(text, isError = false) {
  const el = $("message");
  el.textContent = text;
  el.classList.toggle("error", isError);
}

function fail(message) {
  state.status = "error";
  state.error = message;
  say(message, true);
  publish();
}

class NeedsKey extends Error {}

function takeKeyFromFragment() {
  const fragment = new URLSearchParams(location.hash.slice(1));
  const key = fragment.get("key");
  if (!key) return;
  sessionStorage.setItem(KEY_STORAGE, key);
  fragment.delete("key");
  const rest = fragment.toString();
  history.replaceState(null, "", location.pathname + location.search + (rest ? `#${rest}` : ""));
}

async function fetchGlb(src, body) {
  const url = new URL(src, location.href);
  if (url.origin !== location.origin) {
    throw new Error(`src ${src} is not on this server: the viewer loads only its own origin's URLs`);
  }
  const headers = { Accept: "model/gltf-binary" };
  const key = sessionStorage.getItem(KEY_STORAGE);
  if (key) headers.Authorization = `Bearer ${key}`;
  const init = { headers, credentials: "omit", referrerPolicy: "no-referrer" };
  if (body) {
    try {
      JSON.parse(body);
    } catch (error) {
      throw new Error(`the body for ${src} is not JSON (${error.message})`);
    }
    Object.assign(init, { method: "POST", body });
    headers["Content-Type"] = "application/json";
  }
  const response = await fetch(url, init);
  if (response.status === 401) throw new NeedsKey(`${src}: this server wants an API key`);
  if (!response.ok) {
    let detail = response.statusText;
    try {
      detail = (await response.json()).detail ?? detail;
    } catch {
      // not problem+json: keep the status text
    }
    throw new Error(`${src}: ${response.status} ${detail}`);
  }
  return response.arrayBuffer();
}

function askForKey() {
  const form = $("key-form");
  form.hidden = false;
  state.status = "needs-key";
  say("this server wants an API key: enter one to load the motion", true);
  publish();
  return new Promise((resolve) => {
    form.addEventListener(
      "submit",
      (event) => {
        event.preventDefault();
        sessionStorage.setItem(KEY_STORAGE, $("key-input").value.trim());
        $("key-input").value = "";
        form.hidden = true;
        state.status = "loading";
        resolve();
      },
      { once: true },
    );
  });
}

// The joint whose ground track is the character's path: the moving pelvis our files name in the
// skin's extras (Bandai's Hips, not the still joint_Root), else the skin's first joint.
function pelvisObjects(gltf) {
  const json = gltf.parser.json;
  const byNode = new Map();
  gltf.scene.traverse((object) => {
    const ref = gltf.parser.associations.get(object);
    if (ref && ref.nodes !== undefined) byNode.set(ref.nodes, object);
  });
  return (json.skins ?? []).map((skin) => {
    const pelvis = skin.extras?.motionmodel?.pelvis ?? 0;
    return { name: skin.name ?? `character ${skin.joints[0]}`, object: byNode.get(skin.joints[pelvis] ?? skin.joints[0]) };
  });
}

function makeRenderer(stage) {
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (error) {
    throw new Error(`WebGL is not available in this browser (${error.message})`);
  }
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(stage.clientWidth, stage.clientHeight);
  stage.appendChild(renderer.domElement);
  return renderer;
}

async function main() {
  takeKeyFromFragment();
  publish();
  if (sources.length === 0) {
    fail("no src: open /viewer?src=/v1/motions/ID/glb#key=YOUR_API_KEY (src may repeat)");
    return;
  }
  const loader = new GLTFLoader();
  const loaded = [];
  for (const [k, src] of sources.entries()) {
    let buffer;
    for (;;) {
      try {
        buffer = await fetchGlb(src, bodies[k]);
        break;
      } catch (error) {
        if (!(error instanceof NeedsKey)) throw error;
        await askForKey();
      }
    }
    try {
      loaded.push(await loader.parseAsync(buffer, ""));
    } catch (error) {
      throw new Error(`${src}: not a glTF binary three.js can read (${error.message ?? error})`);
    }
  }

  const stage = $("stage");
  const renderer = makeRenderer(stage);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x1d2127);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 2.0));
  const sun = new THREE.DirectionalLight(0xffffff, 2.0);
  sun.position.set(3, 10, 6);
  scene.add(sun);

  const mixers = [];
  const meshes = [];
  const pelvises = [];
  let duration = 0;
  let fps = 30;
  for (const gltf of loaded) {
    scene.add(gltf.scene);
    const mixer = new THREE.AnimationMixer(gltf.scene);
    const clip = gltf.animations[0];
    if (clip) {
      mixer.clipAction(clip).play();
      duration = Math.max(duration, clip.duration);
    }
    fps = gltf.parser.json.animations?.[0]?.extras?.motionmodel?.fps ?? fps;
    mixers.push(mixer);
    gltf.scene.traverse((object) => {
      if (object.isSkinnedMesh) {
        object.frustumCulled = false; // the rest-pose bounds say nothing about where it walks
        meshes.push(object);
      }
    });
    pelvises.push(...pelvisObjects(gltf));
  }
  if (meshes.length === 0) throw new Error("no skinned character in the file(s)");

  // A looping action at exactly its duration wraps to frame 0: the last frame is just before it.
  const lastTime = Math.max(0, duration - 1e-4);
  const setTime = (t) => {
    for (const mixer of mixers) mixer.setTime(Math.min(t, lastTime));
    scene.updateMatrixWorld(true);
  };

  // Each pelvis's ground track over the whole animation, drawn as a line in its body's colour.
  const steps = Math.max(2, Math.min(600, Math.ceil(duration * 30) + 1));
  const tracks = pelvises.map(() => []);
  const position = new THREE.Vector3();
  for (let k = 0; k < steps; k += 1) {
    setTime((duration * k) / (steps - 1));
    pelvises.forEach((p, c) => {
      if (!p.object) return;
      p.object.getWorldPosition(position);
      tracks[c].push(new THREE.Vector3(position.x, PATH_HEIGHT_M, position.z));
    });
  }
  setTime(0);
  const extent = new THREE.Box3(new THREE.Vector3(-1, 0, -1), new THREE.Vector3(1, 1.8, 1));
  tracks.forEach((points, c) => {
    if (points.length === 0) return;
    const colour = meshes[c]?.material?.color ?? new THREE.Color(0xffffff);
    const line = new THREE.Line(
      new THREE.BufferGeometry().setFromPoints(points),
      new THREE.LineBasicMaterial({ color: colour.clone().offsetHSL(0, 0, 0.15) }),
    );
    line.name = `${pelvises[c].name}/path`;
    scene.add(line);
    for (const p of points) extent.expandByPoint(p);
  });
  state.paths = tracks.map((points) => points.map((p) => [+p.x.toFixed(3), +p.z.toFixed(3)]));

  const centre = extent.getCenter(new THREE.Vector3());
  const size = extent.getSize(new THREE.Vector3());
  const span = Math.max(size.x, size.z, 2);
  const gridSize = 2 * Math.ceil(span / 2 + 2);
  const grid = new THREE.GridHelper(gridSize, gridSize, 0x6b7480, 0x3a4048);
  grid.position.set(Math.round(centre.x), 0, Math.round(centre.z));
  scene.add(grid);

  const camera = new THREE.PerspectiveCamera(40, stage.clientWidth / stage.clientHeight, 0.05, 500);
  camera.position.set(centre.x + span * 0.55, 1.0 + span * 0.35, centre.z + span * 0.7);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(centre.x, 0.9, centre.z);
  controls.update();
  window.addEventListener("resize", () => {
    camera.aspect = stage.clientWidth / stage.clientHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(stage.clientWidth, stage.clientHeight);
  });

  const play = $("play");
  const timeline = $("timeline");
  const clockText = $("clock");
  let playing = true;
  let time = 0;
  let nextSample = 0;
  timeline.max = String(duration);
  timeline.step = String(1 / fps);
  play.disabled = timeline.disabled = false;
  const setPlaying = (on) => {
    playing = on;
    play.textContent = on ? "Pause" : "Play";
  };
  play.addEventListener("click", () => setPlaying(!playing));
  timeline.addEventListener("input", () => {
    setPlaying(false);
    time = Number(timeline.value);
  });
  window.addEventListener("keydown", (event) => {
    if (event.target instanceof HTMLInputElement && event.target.type === "password") return;
    if (event.code === "Space") setPlaying(!playing);
    else if (event.code === "ArrowRight" || event.code === "ArrowLeft") {
      setPlaying(false);
      time = Math.min(duration, Math.max(0, time + (event.code === "ArrowRight" ? 1 : -1) / fps));
    } else return;
    event.preventDefault();
  });

  Object.assign(state, {
    status: "playing",
    characters: meshes.length,
    names: pelvises.map((p) => p.name),
    duration,
    fps,
  });
  say(`${meshes.length} character${meshes.length === 1 ? "" : "s"}, ${duration.toFixed(2)} s at ${+fps.toFixed(3)} fps`);

  const box = new THREE.Box3();
  const clock = new THREE.Clock();
  renderer.setAnimationLoop(() => {
    const dt = clock.getDelta();
    if (playing && duration > 0) time = (time + dt) % duration;
    setTime(time);
    if (document.activeElement !== timeline) timeline.value = String(time);
    clockText.textContent = `${time.toFixed(2)} / ${duration.toFixed(2)} s`;
    controls.update();
    renderer.render(scene, camera);
    state.frames_rendered += 1;
    state.time = time;
    state.status = playing ? "playing" : "paused";
    state.clock_s += dt;
    if (state.clock_s >= nextSample) {
      nextSample = state.clock_s + SAMPLE_EVERY_S;
      if (state.samples.length < MAX_SAMPLES) {
        const boxes = meshes.map((mesh) => {
          mesh.computeBoundingBox(); // with the bones' current pose applied (SkinnedMesh)
          box.copy(mesh.boundingBox).applyMatrix4(mesh.matrixWorld);
          return [...box.min.toArray(), ...box.max.toArray()].map((v) => +v.toFixed(4));
        });
        state.samples.push({ time: +time.toFixed(4), boxes });
      }
      publish();
    }
  });
}

main().catch((error) => fail(error.message ?? String(error)));
