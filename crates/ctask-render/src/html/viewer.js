// The ctask plan viewer. It reads the plan from the page's JSON, loads the inlined three.js
// modules from blob URLs (so that nothing is fetched), poses the robot by forward kinematics
// over the plan's configurations, and checks itself against the numbers ctask computed.

const problems = [];
const requests = [];
let checked = false;

window.addEventListener('error', (e) => fail('error: ' + (e.message || e.error)));
window.addEventListener('unhandledrejection', (e) =>
  fail('unhandled rejection: ' + ((e.reason && e.reason.stack) || e.reason)));
document.addEventListener('securitypolicyviolation', (e) => {
  requests.push(e.blockedURI + ' (' + e.violatedDirective + ')');
  writeCheck();
});
const consoleError = console.error.bind(console);
console.error = (...args) => {
  fail('console.error: ' + args.map(String).join(' '));
  consoleError(...args);
};

function fail(message) {
  problems.push(message);
  writeCheck();
}

// The verdict a test reads: `ok` and a few facts, or `fail` and what went wrong. It is
// written once the page is drawn, and again if anything goes wrong later.
const facts = [];
function writeCheck() {
  if (!checked) return;
  const el = document.getElementById('ctask-check');
  const lines = [];
  for (const r of requests) lines.push('request: ' + r);
  for (const entry of performance.getEntriesByType('resource')) {
    if (!entry.name.startsWith('blob:')) lines.push('request: ' + entry.name);
  }
  lines.push(...problems);
  el.textContent = (lines.length === 0 ? 'ok' : 'fail') + '\n' + [...lines, ...facts].join('\n');
  el.dataset.status = lines.length === 0 ? 'ok' : 'fail';
}

const source = (id) => document.getElementById(id).textContent;
const blobUrl = (text) => URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));
const coreUrl = blobUrl(source('three-core'));
const moduleUrl = blobUrl(source('three-module').replaceAll('"./three.core.min.js"', JSON.stringify(coreUrl)));
const orbitUrl = blobUrl(source('three-orbit').replace("from 'three';", 'from ' + JSON.stringify(moduleUrl) + ';'));

try {
  const THREE = await import(moduleUrl);
  const { OrbitControls } = await import(orbitUrl);
  main(THREE, OrbitControls);
} catch (e) {
  checked = true;
  fail('the viewer did not start: ' + ((e && e.stack) || e));
}

function main(THREE, OrbitControls) {
  const data = JSON.parse(source('ctask-plan'));
  const R = data.robot;
  const TAU = 2 * Math.PI;
  const COLORS = {
    robot: 0x4f74a8,
    fixed: 0xc8b393,
    object: 0xe8663d,
    region: 0x3fae6b,
    held: 0xffb000,
    tool: 0x7a3cc2,
    base: 0x2a6f97,
    grasp: 0x1a9e4b,
    release: 0xc2185b,
  };

  // Poses are [x, y, z, qw, qx, qy, qz]; three.js takes quaternions as (x, y, z, w).
  const ONE = new THREE.Vector3(1, 1, 1);
  const poseMatrix = (p, m = new THREE.Matrix4()) =>
    m.compose(new THREE.Vector3(p[0], p[1], p[2]), new THREE.Quaternion(p[4], p[5], p[6], p[3]), ONE);

  // ---- Forward kinematics over the joint tree (joints come in topological order).
  const base = poseMatrix(R.base);
  const origins = R.joints.map((j) => poseMatrix(j.origin));
  const axes = R.joints.map((j) => new THREE.Vector3(j.axis[0], j.axis[1], j.axis[2]));
  const motion = new THREE.Matrix4();
  const newLinks = () => R.links.map(() => new THREE.Matrix4());
  function fk(q, out) {
    out[R.root].copy(base);
    R.joints.forEach((j, i) => {
      const m = out[j.child].multiplyMatrices(out[j.parent], origins[i]);
      const v = j.var;
      if (j.kind === 'revolute') {
        m.multiply(motion.makeRotationAxis(axes[i], q[v]));
      } else if (j.kind === 'prismatic') {
        m.multiply(motion.makeTranslation(axes[i].x * q[v], axes[i].y * q[v], axes[i].z * q[v]));
      } else if (j.kind === 'planar') {
        m.multiply(motion.makeRotationZ(q[v + 2]).setPosition(q[v], q[v + 1], 0));
      }
    });
    return out;
  }

  // ---- The plan replayed once: the configuration and the objects before each segment.
  const segs = data.segments;
  const nObj = data.objects.length;
  const L = newLinks();
  const states = [];
  {
    const q = data.start.q.slice();
    let free = data.objects.map((o) => poseMatrix(o.pose));
    let held = new Array(nObj).fill(null);
    fk(q, L);
    for (const [o, l] of data.start.attached) {
      held[o] = { link: l, rel: L[l].clone().invert().multiply(free[o]) };
    }
    const worldOf = (o) => (held[o] ? L[held[o].link].clone().multiply(held[o].rel) : free[o]);
    for (const s of segs) {
      states.push({ q: q.slice(), free, held });
      if (s.kind === 'motion') {
        const last = s.path[s.path.length - 1];
        s.vars.forEach((v, k) => { q[v] = last[k]; });
      } else if (s.kind === 'attach') {
        fk(q, L);
        const rel = L[s.link].clone().invert().multiply(worldOf(s.object));
        held = held.slice();
        held[s.object] = { link: s.link, rel };
      } else if (s.kind === 'detach') {
        free = free.slice();
        free[s.object] = poseMatrix(s.pose);
        held = held.slice();
        held[s.object] = null;
      }
    }
    states.push({ q: q.slice(), free, held });
  }

  // The configuration at time t, and the replayed state that holds then.
  const duration = data.duration;
  function segmentAt(t) {
    let lo = 0;
    let hi = segs.length - 1;
    if (hi < 0 || t < segs[0].t0) return -1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (segs[mid].t0 <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  function configurationAt(t, q) {
    const i = segmentAt(t);
    if (i < 0) return { index: -1, state: states[0] };
    const s = segs[i];
    if (t >= duration) {
      q.splice(0, q.length, ...states[segs.length].q);
      return { index: i, state: states[segs.length] };
    }
    const before = states[i];
    q.splice(0, q.length, ...before.q);
    if (s.kind !== 'motion') return { index: i, state: states[i + 1] };
    const times = s.times;
    let k = 0;
    while (k + 1 < times.length && times[k + 1] <= t) k++;
    if (k + 1 >= times.length) {
      s.vars.forEach((v, j) => { q[v] = s.path[k][j]; });
    } else {
      const span = times[k + 1] - times[k];
      const a = span > 0 ? (t - times[k]) / span : 1;
      s.vars.forEach((v, j) => {
        const x = s.path[k][j];
        let d = s.path[k + 1][j] - x;
        // A wrapping variable moves the short way round, as the planner's spaces do.
        if (R.wraps[v]) d = d - TAU * Math.round(d / TAU);
        q[v] = x + a * d;
      });
    }
    return { index: i, state: before };
  }

  // ---- The self-check: this page's kinematics and replay against ctask's numbers.
  function comparePoses(what, got, want) {
    const p = new THREE.Vector3();
    const r = new THREE.Quaternion();
    const s = new THREE.Vector3();
    got.decompose(p, r, s);
    const dp = Math.hypot(p.x - want[0], p.y - want[1], p.z - want[2]);
    const dot = Math.abs(r.w * want[3] + r.x * want[4] + r.y * want[5] + r.z * want[6]);
    if (!(dp < 1e-6 && dot > 1 - 1e-9)) {
      problems.push(what + ' is off by ' + dp.toExponential(2) + ' m');
    }
  }
  fk(data.start.q, L).forEach((m, i) => comparePoses('link `' + R.links[i].name + '` at the start', m, data.check.start_links[i]));
  fk(data.check.final_q, L).forEach((m, i) => comparePoses('link `' + R.links[i].name + '` at the end', m, data.check.final_links[i]));
  {
    const end = states[segs.length];
    fk(end.q, L);
    data.objects.forEach((o, i) => {
      const want = data.check.final_objects[o.name];
      if (!want) return;
      const h = end.held[i];
      const m = h ? L[h.link].clone().multiply(h.rel) : end.free[i];
      comparePoses('object `' + o.name + '` at the end', m, want);
    });
  }

  // ---- The scene: z up, as in ctask.
  THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
  const container = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setSize(window.innerWidth, window.innerHeight);
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf3f5f8);

  function geometry(shape) {
    switch (shape.type) {
      case 'box':
        return new THREE.BoxGeometry(2 * shape.half[0], 2 * shape.half[1], 2 * shape.half[2]);
      case 'sphere':
        return new THREE.SphereGeometry(shape.r, 32, 16);
      case 'cylinder':
        // three.js' cylinders stand along y; ctask's along z.
        return new THREE.CylinderGeometry(shape.r, shape.r, shape.h, 40).rotateX(Math.PI / 2);
      case 'capsule': {
        const a = new THREE.Vector3(...shape.a);
        const b = new THREE.Vector3(...shape.b);
        const length = a.distanceTo(b);
        const g = length > 0
          ? new THREE.CapsuleGeometry(shape.r, length, 8, 24)
          : new THREE.SphereGeometry(shape.r, 32, 16);
        if (length > 0) {
          const dir = b.clone().sub(a).normalize();
          g.applyQuaternion(new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir));
        }
        return g.translate((a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2);
      }
      case 'hull': {
        const g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.Float32BufferAttribute(shape.vertices.flat(), 3));
        g.setIndex(shape.triangles.flat());
        // Flat faces: every triangle keeps its own normal.
        const flat = g.toNonIndexed();
        flat.computeVertexNormals();
        return flat;
      }
      default:
        throw new Error('unknown shape kind ' + shape.type);
    }
  }
  const edgeMaterial = new THREE.LineBasicMaterial({ color: 0x1d2733, transparent: true, opacity: 0.35 });
  function solid(shape, material, edges = true) {
    const g = geometry(shape);
    const group = new THREE.Group();
    const mesh = new THREE.Mesh(g, material);
    mesh.castShadow = material.opacity === 1;
    mesh.receiveShadow = true;
    group.add(mesh);
    if (edges) group.add(new THREE.LineSegments(new THREE.EdgesGeometry(g, 25), edgeMaterial));
    return group;
  }
  const material = (color, opacity = 1) => new THREE.MeshStandardMaterial({
    color, roughness: 0.65, metalness: 0.05,
    transparent: opacity < 1, opacity, depthWrite: opacity === 1,
  });
  let meshCount = 0;
  const named = [];

  // The robot: one group per link, placed by forward kinematics.
  const robotMaterial = material(COLORS.robot);
  const linkGroups = R.links.map((link) => {
    const g = new THREE.Group();
    g.matrixAutoUpdate = false;
    for (const placed of link.shapes) {
      const s = solid(placed.shape, robotMaterial);
      s.matrixAutoUpdate = false;
      poseMatrix(placed.origin, s.matrix);
      g.add(s);
      meshCount++;
    }
    g.userData.label = 'link ' + link.name + ' of ' + R.name;
    named.push(g);
    scene.add(g);
    return g;
  });

  // The world: fixed objects, movable objects (with a ghost where each starts) and regions.
  const objectGroups = data.objects.map((o, i) => {
    const m = o.kind === 'region' ? material(COLORS.region, 0.18) : material(COLORS[o.kind]);
    const g = solid(o.shape, m, o.kind !== 'region');
    g.matrixAutoUpdate = false;
    poseMatrix(o.pose, g.matrix);
    g.userData.label = (o.kind === 'fixed' ? 'fixed object ' : o.kind === 'region' ? 'region ' : 'object ') + o.name;
    g.userData.material = m;
    g.userData.index = i;
    named.push(g);
    scene.add(g);
    meshCount++;
    if (o.kind === 'object') {
      const ghost = solid(o.shape, material(COLORS.object, 0.22), false);
      ghost.matrixAutoUpdate = false;
      poseMatrix(o.pose, ghost.matrix);
      scene.add(ghost);
    }
    return g;
  });

  // The tool frames' paths and the base's track, sampled along the whole plan.
  const q = data.start.q.slice();
  const toolPaths = R.tools.map(() => []);
  const basePath = [];
  const planar = R.joints.find((j) => j.kind === 'planar');
  // Evenly in time, and at every waypoint unless there are very many, so that the lines
  // pass through the corners of the plan's paths.
  const sampleTimes = [];
  const n = Math.min(4000, Math.max(200, segs.length * 20));
  for (let k = 0; k <= n; k++) sampleTimes.push((duration * k) / n);
  const waypoints = segs.reduce((sum, s) => sum + (s.kind === 'motion' ? s.times.length : 0), 0);
  if (waypoints <= 20000) for (const s of segs) if (s.kind === 'motion') sampleTimes.push(...s.times);
  sampleTimes.sort((a, b) => a - b);
  const tmp = new THREE.Vector3();
  const bounds = new THREE.Box3();
  for (const t of sampleTimes) {
    configurationAt(t, q);
    fk(q, L);
    R.tools.forEach((tool, k) => {
      const m = L[tool.link].clone().multiply(poseMatrix(tool.offset));
      toolPaths[k].push(tmp.setFromMatrixPosition(m).clone());
    });
    if (planar) basePath.push(tmp.setFromMatrixPosition(L[planar.child]).clone().setZ(0.003));
    for (const m of L) bounds.expandByPoint(tmp.setFromMatrixPosition(m));
  }
  const line = (points, color) => new THREE.Line(
    new THREE.BufferGeometry().setFromPoints(points),
    new THREE.LineBasicMaterial({ color }));
  for (const p of toolPaths) if (p.length > 1) scene.add(line(p, COLORS.tool));
  if (basePath.length > 1) scene.add(line(basePath, COLORS.base));

  // Markers where objects are grasped and released, at the object, sized to the scene.
  const markerRadius = Math.max(0.02, Math.min(0.1, bounds.getSize(new THREE.Vector3()).length() * 0.006));
  segs.forEach((s, i) => {
    if (s.kind !== 'attach' && s.kind !== 'detach') return;
    const st = states[i + 1];
    fk(st.q, L);
    const h = s.kind === 'attach' ? st.held[s.object] : null;
    const m = h ? L[h.link].clone().multiply(h.rel) : st.free[s.object];
    const marker = new THREE.Mesh(
      new THREE.SphereGeometry(markerRadius, 16, 8),
      new THREE.MeshBasicMaterial({ color: s.kind === 'attach' ? COLORS.grasp : COLORS.release }));
    marker.position.setFromMatrixPosition(m);
    marker.userData.label = s.kind + ' ' + data.objects[s.object].name + ' (segment ' + i + ')';
    named.push(marker);
    scene.add(marker);
  });

  for (const g of objectGroups) bounds.union(new THREE.Box3().setFromObject(g));
  if (bounds.isEmpty()) bounds.set(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 1));
  const center = bounds.getCenter(new THREE.Vector3());
  const radius = Math.max(0.5, bounds.getSize(new THREE.Vector3()).length() / 2);

  // Ground: a grid of 1 m (0.1 m for small scenes) cells under everything, catching shadows.
  const floor = Math.min(0, bounds.min.z);
  const extent = Math.ceil(Math.max(bounds.max.x - bounds.min.x, bounds.max.y - bounds.min.y) + 2);
  const cell = radius < 1 ? 0.1 : 1;
  const size = Math.ceil(extent / cell) * cell;
  const grid = new THREE.GridHelper(size, Math.round(size / cell), 0x8895a5, 0xc4ccd6);
  grid.rotation.x = Math.PI / 2;
  grid.position.set(Math.round(center.x / cell) * cell, Math.round(center.y / cell) * cell, floor + 0.0005);
  scene.add(grid);
  const ground = new THREE.Mesh(new THREE.PlaneGeometry(size * 3, size * 3), new THREE.ShadowMaterial({ opacity: 0.18 }));
  ground.position.set(center.x, center.y, floor);
  ground.receiveShadow = true;
  scene.add(ground);

  scene.add(new THREE.HemisphereLight(0xffffff, 0x9aa3ad, 1.9));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.copy(center).add(new THREE.Vector3(-0.5, -0.8, 1.6).multiplyScalar(radius * 2));
  sun.target.position.copy(center);
  sun.castShadow = true;
  sun.shadow.mapSize.set(2048, 2048);
  Object.assign(sun.shadow.camera, {
    left: -radius * 1.5, right: radius * 1.5, top: radius * 1.5, bottom: -radius * 1.5,
    near: 0.01, far: radius * 6,
  });
  sun.shadow.bias = -0.0005;
  scene.add(sun, sun.target);

  const camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, radius / 200, radius * 100);
  camera.position.copy(center).add(new THREE.Vector3(-0.55, -1.25, 0.8).multiplyScalar(radius * 1.45));
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(center);
  controls.update();
  controls.addEventListener('change', draw);

  // ---- Posing the scene at a time.
  let time = 0;
  const heldMaterial = material(COLORS.held);
  function pose(t) {
    const { index, state } = configurationAt(t, q);
    fk(q, L);
    linkGroups.forEach((g, i) => { g.matrix.copy(L[i]); g.matrixWorldNeedsUpdate = true; });
    objectGroups.forEach((g, i) => {
      if (data.objects[i].kind !== 'object') return;
      const h = state.held[i];
      g.matrix.copy(h ? L[h.link].clone().multiply(h.rel) : state.free[i]);
      g.matrixWorldNeedsUpdate = true;
      g.children[0].material = h ? heldMaterial : g.userData.material;
    });
    return index;
  }

  // ---- The panel: title, the segment being played and its actions, the timeline strip.
  const $ = (id) => document.getElementById(id);
  $('title').textContent = data.task + ' — ' + data.source;
  $('status').textContent = (data.solved ? 'solved' : 'not solved') + ' · seed ' + data.seed +
    ' · goal ' + data.goal + (data.failure ? ' · kept failing: ' + data.failure : '');
  $('status').className = data.solved ? 'solved' : 'unsolved';
  const slider = $('time');
  slider.max = String(duration);
  slider.step = String(Math.max(duration / 4000, 1e-4));

  // The strip shows, one block each in plan order, the actions of the first level of the
  // hierarchy where the segments part ways (below the task and any action all share).
  const strip = $('strip');
  const blocks = [];
  let common = 0;
  while (segs.length > 0 && segs.every((s) => s.hierarchy.length > common + 1 &&
    s.hierarchy[common] === segs[0].hierarchy[common])) common++;
  segs.forEach((s, i) => {
    const name = s.hierarchy[Math.min(common, s.hierarchy.length - 1)] || s.kind;
    const last = blocks[blocks.length - 1];
    if (last && last.name === name) { last.t1 = s.t1; last.to = i; } else blocks.push({ name, t0: s.t0, t1: s.t1, from: i, to: i });
  });
  const hue = (name) => { let h = 0; for (const c of name) h = (h * 31 + c.codePointAt(0)) % 360; return h; };
  for (const b of blocks) {
    const el = document.createElement('div');
    el.className = 'block';
    el.style.flexGrow = String(Math.max(b.t1 - b.t0, 1e-6));
    el.style.background = 'hsl(' + hue(b.name) + ', 55%, 72%)';
    el.textContent = b.name;
    el.title = b.name + ' (segments ' + b.from + '–' + b.to + ')';
    el.addEventListener('click', () => { pause(); setTime(b.t0 + 1e-9); });
    strip.appendChild(el);
    b.el = el;
  }

  let shown = -2;
  function describe(index) {
    if (index === shown) return;
    shown = index;
    const seg = $('segment');
    const hier = $('hierarchy');
    hier.replaceChildren();
    for (const b of blocks) b.el.classList.toggle('current', index >= b.from && index <= b.to);
    if (index < 0) {
      seg.textContent = segs.length === 0 ? 'the plan has no segments' : 'start';
      return;
    }
    const s = segs[index];
    let what = s.kind;
    if (s.kind === 'motion') what = 'motion of ' + s.group + ' (' + s.path.length + ' waypoints)';
    if (s.kind === 'attach') what = 'attach ' + data.objects[s.object].name + ' to ' + R.links[s.link].name;
    if (s.kind === 'detach') what = 'detach ' + data.objects[s.object].name;
    if (s.kind === 'fact') what = (s.value ? 'set ' : 'clear ') + s.fact;
    seg.textContent = 'segment ' + (index + 1) + ' of ' + segs.length + ': ' + what;
    s.hierarchy.forEach((part, k) => {
      if (k > 0) hier.append(' › ');
      const span = document.createElement('span');
      span.textContent = part;
      if (k === s.hierarchy.length - 1) span.className = 'leaf';
      hier.append(span);
    });
  }

  function draw() {
    renderer.render(scene, camera);
  }
  function setTime(t) {
    time = Math.min(Math.max(t, 0), duration);
    slider.value = String(time);
    $('clock').textContent = time.toFixed(1) + ' / ' + duration.toFixed(1) + ' s';
    describe(pose(time));
    draw();
  }

  let playing = false;
  let last = 0;
  function frame(now) {
    if (!playing) return;
    const dt = Math.min((now - last) / 1000, 0.1);
    last = now;
    setTime(time + dt * Number($('speed').value));
    if (time >= duration) pause(); else requestAnimationFrame(frame);
  }
  function play() {
    if (duration <= 0) return;
    if (time >= duration) setTime(0);
    playing = true;
    $('play').textContent = 'Pause';
    last = performance.now();
    requestAnimationFrame(frame);
  }
  function pause() {
    playing = false;
    $('play').textContent = 'Play';
  }
  $('play').addEventListener('click', () => (playing ? pause() : play()));
  slider.addEventListener('input', () => { pause(); setTime(Number(slider.value)); });
  window.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && e.target.tagName !== 'SELECT') { e.preventDefault(); if (playing) pause(); else play(); }
  });

  // `#t=F` shows the plan at fraction F of its length, paused; `&bare` hides the panels, for
  // a picture of the scene alone.
  function fromHash() {
    const hash = window.location.hash;
    document.body.classList.toggle('bare', /(?:^#|&)bare(?:&|$)/.test(hash));
    const m = /(?:^#|&)t=([0-9.eE+-]+)/.exec(hash);
    if (!m) return false;
    const f = Number(m[1]);
    if (!Number.isFinite(f)) return false;
    pause();
    setTime(Math.min(Math.max(f, 0), 1) * duration);
    return true;
  }
  window.addEventListener('hashchange', fromHash);

  window.addEventListener('resize', () => {
    camera.aspect = window.innerWidth / window.innerHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(window.innerWidth, window.innerHeight);
    draw();
  });

  // Names under the pointer.
  const ray = new THREE.Raycaster();
  const pointer = new THREE.Vector2();
  const tip = $('tip');
  renderer.domElement.addEventListener('pointermove', (e) => {
    pointer.set((e.clientX / window.innerWidth) * 2 - 1, -(e.clientY / window.innerHeight) * 2 + 1);
    ray.setFromCamera(pointer, camera);
    const hit = ray.intersectObjects(named, true).find((h) => h.object.isMesh);
    let o = hit && hit.object;
    while (o && !o.userData.label) o = o.parent;
    tip.hidden = !o;
    if (o) {
      tip.textContent = o.userData.label;
      tip.style.left = e.clientX + 14 + 'px';
      tip.style.top = e.clientY + 14 + 'px';
    }
  });

  // The legend.
  const legend = $('legend');
  for (const [key, label] of [
    ['robot', 'robot ' + R.name], ['fixed', 'fixed objects'], ['object', 'movable objects (faint: at the start)'],
    ['held', 'held object'], ['region', 'regions'], ['tool', 'tool path'], ['base', 'base track'],
    ['grasp', 'grasped here'], ['release', 'released here'],
  ]) {
    const row = document.createElement('div');
    const sw = document.createElement('span');
    sw.className = 'swatch';
    sw.style.background = '#' + COLORS[key].toString(16).padStart(6, '0');
    row.append(sw, label);
    legend.append(row);
  }

  if (!fromHash()) {
    setTime(0);
    play();
  }
  fk(q, L);
  R.tools.forEach((tool) => {
    const p = new THREE.Vector3().setFromMatrixPosition(L[tool.link].clone().multiply(poseMatrix(tool.offset)));
    facts.push('tool ' + tool.name + ' at ' + [p.x, p.y, p.z].map((x) => x.toFixed(4)).join(' '));
  });
  facts.push('time ' + time.toFixed(3), 'segments ' + segs.length, 'shapes ' + meshCount, 'duration ' + duration.toFixed(3),
    'webgl ' + (renderer.getContext() ? 'yes' : 'no'));
  checked = true;
  writeCheck();
}
