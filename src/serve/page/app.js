// The page of `raytracer serve`: runs the project's WGSL megakernel in the browser's WebGPU over
// the buffers the server flattened, accumulates samples progressively, and shows the mean
// through a small display shader. Everything about the kernel's interface (bindings, frame
// parameters, record layout, entry point) comes from /api/layout, written by the Rust side;
// the page only knows the names below, and refuses a kernel that asks for others.
"use strict";

// The frame parameters this page sets, by the names /api/layout gives them.
const FRAME_VALUES = [
  "first_sample", "sample_count", "rect_x", "rect_y", "rect_width", "rect_height",
  "band_x", "band_y", "band_width", "features", "loop_check",
];
// The roles of the frame bindings this page makes buffers for.
const FRAME_ROLES = ["params", "accumulation", "features"];
// A step (several dispatches) aims at this many milliseconds, so the page stays responsive.
const STEP_MS = 40;

const query = new URLSearchParams(location.search);
const REPORT = query.has("report");
const $ = (id) => document.getElementById(id);

const state = {
  layout: null, device: null, pipeline: null, groupLayouts: null, display: null,
  kernels: null, // the pipelines made, by scene kernel
  kernelMs: 0,   // how long the last one took: its module and pipeline
  name: "scene", adapterName: "",
  // How the record tables are bound (openDevice): the adapter's storage textures a stage, and
  // whether the browser's WGSL has read-only storage textures.
  tableAccess: "sampled", storageTextures: 0, readOnlyStorage: false,
  storageForm: "", // a test's page: "compiles", or the compiler's errors in the storage form
  scene: null,      // {generation, width, height, samples, maxDepth, buffers, group, home}
  view: null,       // {from, at, up, fov}
  scale: 1,
  acc: null,        // {width, height, buffer, features, params, group, displayGroup, displayParams}
  samples: 0, target: 0, paused: false, stepSamples: 1,
  pending: [],      // work for the loop: functions run between steps
  wake: null, rate: 0, seen: 0, reloading: Promise.resolve(),
};

function showDiagnostic(text) {
  const box = $("diagnostic");
  box.textContent = text;
  box.hidden = !text;
}

async function report(kind, fields, body) {
  if (!REPORT) return;
  const q = new URLSearchParams({ kind, ...fields });
  await fetch("/api/report?" + q, { method: "POST", body });
}

async function fail(message) {
  showDiagnostic(message);
  $("status").textContent = "stopped";
  await report("message", { status: "error" }, message);
  throw new Error(message);
}

async function fetchOk(url) {
  const response = await fetch(url, { cache: "no-store" });
  if (!response.ok) throw new Error(`${url}: ${response.status} ${await response.text()}`);
  return response;
}

// The kernel's interface as the server describes it, checked against what the page knows.
function checkLayout(layout) {
  for (const b of layout.bindings) {
    if (b.group === 1 && !FRAME_ROLES.includes(b.role)) {
      return `the kernel's frame binding ${b.name} (${b.role}) is unknown to this page`;
    }
  }
  for (const f of layout.frameParams.fields) {
    if (!FRAME_VALUES.includes(f.name) && !f.name.startsWith("_")) {
      return `the kernel's frame parameter ${f.name} is unknown to this page`;
    }
  }
  return null;
}

async function openDevice(layout) {
  if (!navigator.gpu) await fail("this browser has no WebGPU (navigator.gpu is missing)");
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) await fail("WebGPU found no adapter");
  const needed = layout.limits.maxStorageBuffersPerShaderStage;
  if (adapter.limits.maxStorageBuffersPerShaderStage < needed) {
    await fail(`the adapter binds ${adapter.limits.maxStorageBuffersPerShaderStage} storage buffers per stage, the kernel ${needed}`);
  }
  // WebGPU's default limits but for the two sizes, raised to the adapter's for large scenes.
  const requiredLimits = {};
  for (const name of layout.limits.raisedToAdapter) requiredLimits[name] = adapter.limits[name];
  // The record tables are read-only storage textures where the adapter binds enough of them a
  // stage (a software adapter reads them faster), else sampled ones, as the native renderer does.
  const tables = layout.recordTables;
  state.storageTextures = adapter.limits.maxStorageTexturesPerShaderStage;
  state.readOnlyStorage = Boolean(navigator.gpu.wgslLanguageFeatures?.has("readonly_and_readwrite_storage_textures"));
  state.tableAccess = state.readOnlyStorage && state.storageTextures >= tables.storageTextures ? "storage" : "sampled";
  if (state.tableAccess === "storage") requiredLimits.maxStorageTexturesPerShaderStage = tables.storageTextures;
  const device = await adapter.requestDevice({ requiredLimits });
  device.lost.then((info) => showDiagnostic(`the WebGPU device was lost: ${info.message}`));
  const info = adapter.info || {};
  state.adapterName = [info.vendor, info.architecture, info.description].filter(Boolean).join(" ") || "WebGPU";
  return device;
}

// The bind group layout entry of a binding the server describes: an RGBA32F texture, a record
// table (an RGBA32Uint array texture, storage or sampled by `state.tableAccess`), or a buffer.
function bindingEntry(b) {
  const entry = { binding: b.binding, visibility: GPUShaderStage.COMPUTE };
  if (b.type === "texture-2d") return { ...entry, texture: { sampleType: "unfilterable-float" } };
  if (b.type === "records" && state.tableAccess === "storage") {
    return { ...entry, storageTexture: { access: "read-only", format: "rgba32uint", viewDimension: "2d-array" } };
  }
  if (b.type === "records") return { ...entry, texture: { sampleType: "uint", viewDimension: "2d-array" } };
  return { ...entry, buffer: { type: b.type, hasDynamicOffset: b.dynamicOffset } };
}

// The module this browser's compiler makes of `code`, read from `file`, and the errors it
// finds, each as file:line:column: message.
async function compileModule(device, code, file) {
  const module = device.createShaderModule({ code, label: file });
  const info = await module.getCompilationInfo();
  const errors = info.messages.filter((m) => m.type === "error")
    .map((m) => `${file}:${m.lineNum}:${m.linePos}: ${m.message}`);
  return { module, errors };
}

// The errors this browser's compiler finds in the served source `code` (`render.wgsl`).
async function compileErrors(device, code) {
  return (await compileModule(device, code, "render.wgsl")).errors;
}

async function compile(device, layout, kernel) {
  const errors = await compileErrors(device, kernel);
  if (errors.length) await fail("the kernel does not compile here:\n" + errors.join("\n"));
  const groups = [0, 1].map((group) => device.createBindGroupLayout({
    entries: layout.bindings.filter((b) => b.group === group).map(bindingEntry),
  }));
  return { groups, kernels: new Map() };
}

// The WGSL of a scene's kernel (`image.kernel`: its traversal stack and its flags) when the page
// has not made its pipeline yet, else null. The server writes the kernel as the native renderer
// builds it, the code its flags close pruned, so the browser's compiler never translates what
// the scene cannot reach.
async function kernelCode(image) {
  if (state.kernels.has(JSON.stringify(image.kernel))) return null;
  const url = `/api/kernel?generation=${image.generation}&tables=${state.tableAccess}`;
  return { url, text: await (await fetchOk(url)).text() };
}

// The pipeline of one scene's kernel, made once per distinct kernel from its `code`
// (`kernelCode`): a reload with the same features reuses it.
async function kernelFor(image, code) {
  const key = JSON.stringify(image.kernel);
  const made = state.kernels.get(key);
  if (made) return made;
  const { device, layout } = state;
  const start = performance.now();
  const { module, errors } = await compileModule(device, code.text, code.url);
  if (errors.length) await fail("the scene's kernel does not compile here:\n" + errors.join("\n"));
  device.pushErrorScope("validation");
  const created = await device.createComputePipelineAsync({
    layout: device.createPipelineLayout({ bindGroupLayouts: state.groupLayouts }),
    compute: { module, entryPoint: layout.entryPoint },
  }).catch((err) => err);
  const error = await device.popErrorScope();
  if (error || created instanceof Error) await fail(`the kernel's pipeline: ${(error || created).message}`);
  const pipeline = created;
  state.kernelMs = performance.now() - start;
  state.kernels.set(key, pipeline);
  return pipeline;
}

// The display: the mean of each pixel's fixed-point sums, clamped and sRGB-encoded to 8 bits
// as the film's PNG writer does, by a small compute pass into a buffer of RGBA pixels that is
// read back and put on a 2D canvas (a WebGPU canvas is not shown by every browser, headless
// ones included). Offsets come from the record layout the server describes.
function displayShader(layout) {
  const r = layout.accumulationRecord;
  return `
struct Display { pixels: u32, _a: u32, _b: u32, _c: u32 }
@group(0) @binding(0) var<uniform> display: Display;
@group(0) @binding(1) var<storage, read> records: array<u32>;
@group(0) @binding(2) var<storage, read_write> rgba: array<u32>;
const STRIDE: u32 = ${r.size / 4}u;
const SUM: u32 = ${r.sum / 4}u;
const SAMPLES: u32 = ${r.samples / 4}u;
const SCALE: f32 = ${layout.fixedScale.toFixed(1)};
fn encode(l: f32) -> u32 {
  let c = clamp(l, 0.0, 1.0);
  var s = 1.055 * pow(c, 1.0 / 2.4) - 0.055;
  if c <= 0.0031308 { s = 12.92 * c; }
  return u32(round(s * 255.0));
}
@compute @workgroup_size(64)
fn tonemap(@builtin(global_invocation_id) id: vec3<u32>) {
  let i = id.x + id.y * 65535u * 64u;
  if i >= display.pixels { return; }
  let base = i * STRIDE;
  let n = records[base + SAMPLES];
  var packed = 0xff000000u;
  if n > 0u {
    for (var k = 0u; k < 3u; k += 1u) {
      let low = records[base + SUM + 2u * k];
      let high = records[base + SUM + 2u * k + 1u];
      packed |= encode((f32(high) * 4294967296.0 + f32(low)) / SCALE / f32(n)) << (8u * k);
    }
  }
  rgba[i] = packed;
}`;
}

function makeDisplay(device, layout) {
  const module = device.createShaderModule({ code: displayShader(layout), label: "display" });
  const pipeline = device.createComputePipeline({ layout: "auto", compute: { module, entryPoint: "tonemap" } });
  return { pipeline, context: $("view").getContext("2d") };
}

// ---- scene and view ----

function sceneBuffers(device, meta, blob) {
  const byName = new Map(state.layout.bindings.filter((b) => b.group === 0).map((b) => [b.name, b]));
  const buffers = [];
  for (const part of meta.buffers) {
    const binding = byName.get(part.name);
    if (!binding) throw new Error(`the scene's buffer ${part.name} is not a binding of the kernel`);
    if (binding.type === "texture-2d") {
      // An RGBA32F texture read with textureLoad (the environment map), its rows in the blob.
      const size = { width: part.width, height: part.height };
      const texture = device.createTexture({
        size, format: "rgba32float", label: part.name,
        usage: GPUTextureUsage.TEXTURE_BINDING | GPUTextureUsage.COPY_DST,
      });
      device.queue.writeTexture({ texture }, blob, { offset: part.offset, bytesPerRow: 16 * part.width, rowsPerImage: part.height }, size);
      buffers.push({ binding: binding.binding, name: part.name, buffer: texture, view: texture.createView() });
      continue;
    }
    if (binding.type === "records") {
      // A record table: RGBA32Uint layers, each a record's next 16 bytes, layer by layer in the blob.
      const size = { width: part.width, height: part.height, depthOrArrayLayers: part.layers };
      const texture = device.createTexture({
        size, format: "rgba32uint", label: part.name,
        usage: (state.tableAccess === "storage" ? GPUTextureUsage.STORAGE_BINDING : GPUTextureUsage.TEXTURE_BINDING) | GPUTextureUsage.COPY_DST,
      });
      device.queue.writeTexture({ texture }, blob, { offset: part.offset, bytesPerRow: 16 * part.width, rowsPerImage: part.height }, size);
      buffers.push({ binding: binding.binding, name: part.name, buffer: texture, view: texture.createView({ dimension: "2d-array" }) });
      continue;
    }
    const uniform = binding.type === "uniform";
    const usage = (uniform ? GPUBufferUsage.UNIFORM : GPUBufferUsage.STORAGE) | GPUBufferUsage.COPY_DST;
    const buffer = device.createBuffer({ size: part.size, usage, label: part.name });
    device.queue.writeBuffer(buffer, 0, blob, part.offset, part.size);
    buffers.push({ binding: binding.binding, name: part.name, buffer });
  }
  const group = device.createBindGroup({
    layout: state.groupLayouts[0],
    entries: buffers.map((b) => ({ binding: b.binding, resource: b.view || { buffer: b.buffer } })),
  });
  return { buffers, group };
}

function homeView(meta) {
  const c = meta.camera;
  return { from: c.lookFrom, at: c.lookAt, up: c.up, fov: c.fieldOfView };
}

const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);

// Fetches the scene of the latest generation; a broken one keeps the image and shows why.
async function reload() {
  const meta = await (await fetchOk("/api/scene")).json();
  state.name = meta.name;
  if (!meta.ok) {
    showDiagnostic(meta.diagnostic);
    await report("message", { status: "broken", generation: String(meta.generation) }, meta.diagnostic);
    if (state.acc) await reportImage("kept");
    return;
  }
  showDiagnostic("");
  const image = meta.image;
  if (state.scene && state.scene.generation === image.generation) return;
  const blob = await (await fetchOk(`/api/buffers?generation=${image.generation}`)).arrayBuffer();
  const code = await kernelCode(image);
  const home = homeView(image);
  const keepView = state.scene && state.view && same(state.scene.home, home);
  enqueue(async () => {
    state.pipeline = await kernelFor(image, code);
    const { buffers, group } = sceneBuffers(state.device, image, blob);
    if (state.scene) for (const b of state.scene.buffers) b.buffer.destroy();
    state.scene = {
      generation: image.generation, width: image.width, height: image.height,
      samples: image.samples, maxDepth: image.maxDepth, buffers, group, home,
    };
    state.target = Number(query.get("spp")) || image.samples;
    if (!keepView) state.view = { ...home };
    await applyView();
  });
}

function sceneBuffer(name) {
  return state.scene.buffers.find((b) => b.name === name).buffer;
}

function viewQuery(extra) {
  const v = state.view, s = state.scene;
  const width = Math.max(1, Math.round(s.width * state.scale));
  const height = Math.max(1, Math.round(s.height * state.scale));
  return new URLSearchParams({
    generation: String(s.generation), from: v.from.join(","), at: v.at.join(","),
    up: v.up.join(","), fov: String(v.fov), width: String(width), height: String(height), ...extra,
  });
}

// The header and camera of the current view, from the server (which lays the camera out as
// the native renderers do), then a fresh accumulation.
async function applyView() {
  if (!state.scene) return;
  const response = await fetch("/api/view?" + viewQuery({}));
  if (response.status === 409) return; // a newer scene is on its way
  if (!response.ok) { showDiagnostic(await response.text()); return; }
  const bytes = await response.arrayBuffer();
  const headerSize = state.layout.headerSize;
  state.device.queue.writeBuffer(sceneBuffer("header"), 0, bytes, 0, headerSize);
  state.device.queue.writeBuffer(sceneBuffer("camera"), 0, bytes, headerSize, state.layout.cameraSize);
  const size = viewQuery({});
  restart(Number(size.get("width")), Number(size.get("height")));
}

function restart(width, height) {
  const device = state.device, layout = state.layout;
  let acc = state.acc;
  if (!acc || acc.width !== width || acc.height !== height) {
    if (acc) { acc.buffer.destroy(); acc.features.destroy(); }
    const usage = GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC | GPUBufferUsage.COPY_DST;
    const buffer = device.createBuffer({ size: width * height * layout.accumulationRecord.size, usage });
    const features = device.createBuffer({ size: layout.featureRecordSize, usage });
    const params = acc ? acc.params : device.createBuffer({
      size: layout.frameParams.size, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST,
    });
    const byRole = { params, accumulation: buffer, features };
    const group = device.createBindGroup({
      layout: state.groupLayouts[1],
      entries: layout.bindings.filter((b) => b.group === 1)
        .map((b) => ({ binding: b.binding, resource: { buffer: byRole[b.role] } })),
    });
    const pixels = width * height;
    const displayParams = acc ? acc.displayParams : device.createBuffer({
      size: 16, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST,
    });
    device.queue.writeBuffer(displayParams, 0, new Uint32Array([pixels, 0, 0, 0]));
    if (acc) { acc.rgba.destroy(); acc.staging.destroy(); }
    const rgba = device.createBuffer({ size: 4 * pixels, usage: GPUBufferUsage.STORAGE | GPUBufferUsage.COPY_SRC });
    const staging = device.createBuffer({ size: 4 * pixels, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
    const displayGroup = device.createBindGroup({
      layout: state.display.pipeline.getBindGroupLayout(0),
      entries: [
        { binding: 0, resource: { buffer: displayParams } },
        { binding: 1, resource: { buffer } },
        { binding: 2, resource: { buffer: rgba } },
      ],
    });
    acc = state.acc = {
      width, height, buffer, features, params, group, displayGroup, displayParams, rgba, staging,
    };
    const canvas = $("view");
    canvas.width = width;
    canvas.height = height;
  }
  const encoder = device.createCommandEncoder();
  encoder.clearBuffer(acc.buffer);
  encoder.clearBuffer(acc.features);
  device.queue.submit([encoder.finish()]);
  state.samples = 0;
  state.rate = 0;
  state.started = performance.now();
}

// ---- the loop ----

function enqueue(work) {
  state.pending.push(work);
  if (state.wake) state.wake();
}

// Offsets (all the first slot) for the dynamic-offset bindings of `group`.
function dynamicOffsets(group) {
  return state.layout.bindings.filter((b) => b.group === group && b.dynamicOffset).map(() => 0);
}

function frameParams(values) {
  const words = new Uint32Array(state.layout.frameParams.size / 4);
  for (const f of state.layout.frameParams.fields) {
    if (f.name in values) words[f.offset / 4] = values[f.name];
  }
  return words;
}

// One step: `count` samples of every pixel, in dispatches within the ray budget.
async function step(count) {
  const { device, layout, pipeline } = state;
  const acc = state.acc, scene = state.scene;
  const paths = Math.max(1, Math.floor(layout.raysPerDispatch / (2 * Math.max(1, scene.maxDepth))));
  const perDispatch = Math.max(1, Math.min(layout.maxSamplesPerDispatch, count,
    Math.floor(paths / (acc.width * acc.height))));
  const rows = Math.max(1, Math.min(acc.height, Math.floor(paths / (acc.width * perDispatch))));
  const [wx, wy] = layout.workgroupSize;
  for (let s = 0; s < count; s += perDispatch) {
    const samples = Math.min(perDispatch, count - s);
    for (let y = 0; y < acc.height; y += rows) {
      const height = Math.min(rows, acc.height - y);
      device.queue.writeBuffer(acc.params, 0, frameParams({
        first_sample: state.samples + s, sample_count: samples, rect_x: 0, rect_y: y,
        rect_width: acc.width, rect_height: height, band_x: 0, band_y: 0,
        band_width: acc.width, features: 0, loop_check: 2,
      }));
      const encoder = device.createCommandEncoder();
      const pass = encoder.beginComputePass();
      pass.setPipeline(pipeline);
      pass.setBindGroup(0, scene.group);
      // The frame parameters are bound by dynamic offset (slot 0: one dispatch per submit).
      pass.setBindGroup(1, acc.group, dynamicOffsets(1));
      pass.dispatchWorkgroups(Math.ceil(acc.width / wx), Math.ceil(height / wy));
      pass.end();
      device.queue.submit([encoder.finish()]);
    }
  }
  await device.queue.onSubmittedWorkDone();
  state.samples += count;
}

// Tone maps the accumulation and shows it; the pixels shown are those saved.
async function draw() {
  const { device, display, acc } = state;
  const pixels = acc.width * acc.height;
  const groups = Math.ceil(pixels / 64);
  const encoder = device.createCommandEncoder();
  const pass = encoder.beginComputePass();
  pass.setPipeline(display.pipeline);
  pass.setBindGroup(0, acc.displayGroup);
  pass.dispatchWorkgroups(Math.min(groups, 65535), Math.ceil(groups / 65535));
  pass.end();
  encoder.copyBufferToBuffer(acc.rgba, 0, acc.staging, 0, 4 * pixels);
  device.queue.submit([encoder.finish()]);
  await acc.staging.mapAsync(GPUMapMode.READ);
  const image = new ImageData(new Uint8ClampedArray(acc.staging.getMappedRange().slice(0)), acc.width, acc.height);
  acc.staging.unmap();
  display.context.putImageData(image, 0, 0);
  state.shown = image;
  state.drawn = performance.now();
}

function showStatus() {
  const rate = state.rate >= 1e6 ? `${(state.rate / 1e6).toFixed(2)} M` : `${(state.rate / 1e3).toFixed(1)} k`;
  const paused = state.paused ? ", paused" : state.samples >= state.target ? ", done" : "";
  const text = `${state.samples}/${state.target} spp, ${rate} samples/s, WebGPU on ${state.adapterName}${paused}`;
  $("status").textContent = text;
  $("title").textContent = state.name;
  document.title = `${state.name}: ${state.samples} spp`;
}

async function loop() {
  for (;;) {
    while (state.pending.length) await state.pending.shift()();
    const acc = state.acc;
    if (!acc || !state.scene || state.paused || state.samples >= state.target) {
      await new Promise((resolve) => { state.wake = resolve; });
      state.wake = null;
      continue;
    }
    const count = Math.min(state.stepSamples, state.target - state.samples);
    const start = performance.now();
    await step(count);
    const ms = performance.now() - start;
    if (ms < STEP_MS / 2 && state.stepSamples < 256) state.stepSamples *= 2;
    if (ms > STEP_MS * 2 && state.stepSamples > 1) state.stepSamples = Math.max(1, state.stepSamples >> 1);
    state.rate = (state.samples * acc.width * acc.height) / Math.max(1e-3, (performance.now() - state.started) / 1e3);
    const done = state.samples >= state.target;
    if (done || !state.drawn || performance.now() - state.drawn > 100) await draw();
    showStatus();
    if (state.samples >= state.target) await reportImage("done");
    await new Promise((resolve) => setTimeout(resolve, 0));
  }
}

// ---- reading back, saving, reporting ----

async function readBack() {
  const { device, acc } = state;
  const size = acc.width * acc.height * state.layout.accumulationRecord.size;
  const staging = device.createBuffer({ size, usage: GPUBufferUsage.MAP_READ | GPUBufferUsage.COPY_DST });
  const encoder = device.createCommandEncoder();
  encoder.copyBufferToBuffer(acc.buffer, 0, staging, 0, size);
  device.queue.submit([encoder.finish()]);
  await staging.mapAsync(GPUMapMode.READ);
  const bytes = staging.getMappedRange().slice(0);
  staging.unmap();
  staging.destroy();
  return bytes;
}

async function reportImage(status) {
  if (!REPORT) return;
  const bytes = await readBack();
  await report("image", {
    status, generation: String(state.scene.generation), width: String(state.acc.width),
    height: String(state.acc.height), samples: String(state.samples),
    tables: state.tableAccess, storageTextures: String(state.storageTextures),
    readOnlyStorage: String(state.readOnlyStorage),
    storageForm: state.storageForm, kernelMs: state.kernelMs.toFixed(0),
  }, bytes);
}

async function save() {
  if (!state.shown) return;
  const canvas = document.createElement("canvas");
  canvas.width = state.shown.width;
  canvas.height = state.shown.height;
  canvas.getContext("2d").putImageData(state.shown, 0, 0);
  const blob = await new Promise((resolve) => canvas.toBlob(resolve, "image/png"));
  const link = document.createElement("a");
  link.href = URL.createObjectURL(blob);
  link.download = `${state.name}.png`;
  link.click();
  setTimeout(() => URL.revokeObjectURL(link.href), 10000);
}

async function showSnippet() {
  if (!state.scene) return;
  const response = await fetch("/api/view?" + viewQuery({ format: "snippet" }));
  const box = $("snippet");
  box.textContent = await response.text();
  box.hidden = false;
}

// ---- camera controls (the same as the window's) ----

const v3 = {
  add: (a, b) => a.map((x, i) => x + b[i]),
  sub: (a, b) => a.map((x, i) => x - b[i]),
  scale: (a, s) => a.map((x) => x * s),
  dot: (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2],
  cross: (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]],
  length: (a) => Math.hypot(a[0], a[1], a[2]),
  unit: (a) => v3.scale(a, 1 / (v3.length(a) || 1)),
};

// Rotates `v` by `angle` radians about the unit axis `k` (Rodrigues).
function rotate(v, k, angle) {
  const c = Math.cos(angle), s = Math.sin(angle);
  return v3.add(v3.add(v3.scale(v, c), v3.scale(v3.cross(k, v), s)), v3.scale(k, v3.dot(k, v) * (1 - c)));
}

// Turns `offset` by yaw about `up` and pitch about the camera's right, never over a pole.
function turn(offset, up, yaw, pitch) {
  const k = v3.unit(up);
  let o = rotate(offset, k, yaw);
  const right = v3.unit(v3.cross(o, k));
  const turned = rotate(o, right, pitch);
  const angle = Math.acos(Math.max(-1, Math.min(1, v3.dot(v3.unit(turned), k))));
  if (angle > 0.02 && angle < Math.PI - 0.02) o = turned;
  return o;
}

function changeView(change) {
  if (!state.view) return;
  change(state.view);
  enqueue(applyView);
}

const ORBIT = 0.005;

function orbit(dx, dy) {
  changeView((v) => { v.from = v3.add(v.at, turn(v3.sub(v.from, v.at), v.up, -dx * ORBIT, -dy * ORBIT)); });
}

function look(dx, dy) {
  changeView((v) => { v.at = v3.add(v.from, turn(v3.sub(v.at, v.from), v.up, -dx * ORBIT, dy * ORBIT)); });
}

function dolly(steps) {
  changeView((v) => {
    const offset = v3.sub(v.from, v.at);
    v.from = v3.add(v.at, v3.scale(offset, Math.pow(0.9, steps)));
  });
}

function fly(forward, right, up, fast) {
  changeView((v) => {
    const dir = v3.sub(v.at, v.from);
    const speed = 0.05 * v3.length(dir) * (fast ? 5 : 1);
    const f = v3.unit(dir), r = v3.unit(v3.cross(f, v.up)), u = v3.unit(v.up);
    const move = v3.add(v3.add(v3.scale(f, forward * speed), v3.scale(r, right * speed)), v3.scale(u, up * speed));
    v.from = v3.add(v.from, move);
    v.at = v3.add(v.at, move);
  });
}

function setupControls() {
  const canvas = $("view");
  let drag = null;
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("pointerdown", (e) => {
    drag = { x: e.clientX, y: e.clientY, look: e.button === 2 || e.shiftKey };
    canvas.setPointerCapture(e.pointerId);
    canvas.focus();
  });
  canvas.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const scale = canvas.width / canvas.clientWidth;
    const dx = (e.clientX - drag.x) * scale, dy = (e.clientY - drag.y) * scale;
    drag.x = e.clientX;
    drag.y = e.clientY;
    (drag.look ? look : orbit)(dx, dy);
  });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("wheel", (e) => { e.preventDefault(); dolly(Math.sign(e.deltaY) * -1); }, { passive: false });
  window.addEventListener("keydown", (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    const fast = e.shiftKey;
    const keys = {
      KeyW: () => fly(1, 0, 0, fast), KeyS: () => fly(-1, 0, 0, fast),
      KeyA: () => fly(0, -1, 0, fast), KeyD: () => fly(0, 1, 0, fast),
      KeyQ: () => fly(0, 0, -1, fast), KeyE: () => fly(0, 0, 1, fast),
      BracketLeft: () => changeView((v) => { v.fov = Math.max(1, v.fov / 1.1); }),
      BracketRight: () => changeView((v) => { v.fov = Math.min(170, v.fov * 1.1); }),
      KeyR: () => changeView((v) => Object.assign(v, state.scene.home)),
      Space: () => togglePause(),
      KeyP: () => save(),
      KeyC: () => showSnippet(),
    };
    const action = keys[e.code];
    if (action) { e.preventDefault(); action(); }
  });
  $("save").onclick = save;
  $("reset").onclick = () => changeView((v) => Object.assign(v, state.scene.home));
  $("pause").onclick = togglePause;
  $("camera").onclick = showSnippet;
  $("scale").onchange = (e) => { state.scale = Number(e.target.value); enqueue(applyView); };
}

function togglePause() {
  state.paused = !state.paused;
  $("pause").textContent = state.paused ? "Resume" : "Pause";
  showStatus();
  if (state.wake) state.wake();
}

// ---- start ----

async function main() {
  const [layout, kernel] = await Promise.all([
    fetchOk("/api/layout").then((r) => r.json()),
    fetchOk("/kernel.wgsl").then((r) => r.text()),
  ]);
  state.layout = layout;
  const mismatch = checkLayout(layout);
  if (mismatch) await fail(mismatch);
  state.device = await openDevice(layout);
  // The served kernel reads the tables as storage textures; the sampled form is its rewrite.
  let source = kernel;
  if (state.tableAccess === "sampled") {
    for (const [storage, sampled] of layout.recordTables.sampledForm) source = source.split(storage).join(sampled);
  }
  // A test's page also compiles the served (storage) form, which an adapter with fewer storage
  // textures never runs, so that its report says whether this browser's compiler takes it.
  if (REPORT) state.storageForm = (await compileErrors(state.device, kernel)).join("\n") || "compiles";
  const { groups, kernels } = await compile(state.device, layout, source);
  state.kernels = kernels;
  state.groupLayouts = groups;
  state.display = makeDisplay(state.device, layout);
  setupControls();
  const events = new EventSource("/api/events");
  events.addEventListener("scene", (e) => {
    const generation = JSON.parse(e.data).generation;
    if (generation <= state.seen) return;
    state.seen = generation;
    state.reloading = state.reloading.then(reload).catch((err) => showDiagnostic(String(err)));
  });
  // The loop runs the queued work too: what fails there stops the page as a failure of main.
  await loop();
}

main().catch(async (err) => {
  if (!$("diagnostic").textContent) showDiagnostic(String(err.stack || err));
  await report("message", { status: "error" }, String(err.stack || err)).catch(() => {});
});
