// The page of `graspq view`: reads the JSON that graspq embedded in <script id="graspq-data"> and
// draws the mesh, the grasps (contacts, normals, friction cones), the table of grasps and their
// metrics, and the disturbance-force surface I(u) with its colour bar. Bundled with three.js by
// esbuild into one script that graspq embeds in every page (web/README.md).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
// three.js's npm version, from package-lock.json (esbuild --define).
/* global GRASPQ_THREE_VERSION */
const THREE_VERSION = typeof GRASPQ_THREE_VERSION === 'string' ? GRASPQ_THREE_VERSION : 'r' + THREE.REVISION;

const BACKGROUND = 0xf4f5f7;
const LARGE_MESH = 20000;  // triangles
const CONTACT_COLOURS = [0xd62728, 0x1f77b4, 0x2ca02c, 0xff7f0e, 0x9467bd, 0x8c564b, 0xe377c2, 0x17becf];

// ---- data --------------------------------------------------------------------------------------

function decodeBase64(text) {
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes.buffer;
}
const float32 = (text) => new Float32Array(decodeBase64(text));
const uint32 = (text) => new Uint32Array(decodeBase64(text));
const uint8 = (text) => new Uint8Array(decodeBase64(text));

function formatNumber(value) {
  if (value === null || value === undefined) return '';
  if (typeof value === 'boolean') return value ? 'yes' : 'no';
  if (typeof value !== 'number') return String(value);
  if (value === 0) return '0';
  const magnitude = Math.abs(value);
  return magnitude >= 1e-3 && magnitude < 1e6 ? String(Number(value.toPrecision(6))) : value.toExponential(4);
}

/// Viridis as the degree-6 polynomial graspq's PLY writer uses (apps/graspq/surface_command.cpp).
function viridis(t) {
  const c = [[0.2777273272234177, 0.005407344544966578, 0.3340998053353061],
    [0.1050930431085774, 1.404613529898575, 1.384590162594685],
    [-0.3308618287255563, 0.214847559468213, 0.09509516302823659],
    [-4.634230498983486, -5.799100973351585, -19.33244095627987],
    [6.228269936347081, 14.17993336680509, 56.69055260068105],
    [4.776384997670288, -13.74514537774601, -65.35303263337234],
    [-5.435455855934631, 4.645852612178535, 26.3124352495832]];
  t = Math.min(1, Math.max(0, t));
  return [0, 1, 2].map((k) => {
    let v = 0;
    for (let i = 6; i >= 0; --i) v = v * t + c[i][k];
    return Math.round(Math.min(1, Math.max(0, v)) * 255);
  });
}

// ---- page layout -------------------------------------------------------------------------------

const STYLE = `
html, body { margin: 0; height: 100%; font: 13px/1.35 system-ui, -apple-system, "Segoe UI", sans-serif; color: #222; }
#gq-app { display: flex; height: 100%; }
#gq-view { position: relative; flex: 1 1 auto; min-width: 0; background: #f4f5f7; }
#gq-view canvas { display: block; width: 100%; height: 100%; outline: none; }
#gq-side { flex: 0 0 460px; min-width: 0; max-width: 45%; display: flex; flex-direction: column; border-left: 1px solid #ccd; background: #fff; }
#gq-side header { padding: 8px 10px; border-bottom: 1px solid #dde; }
#gq-side h1 { font-size: 15px; margin: 0 0 4px; }
#gq-tools { display: flex; flex-wrap: wrap; gap: 6px 10px; align-items: center; margin-top: 6px; }
#gq-tools button { font: inherit; padding: 2px 8px; }
#gq-table-box { flex: 1 1 auto; overflow: auto; }
#gq-table { border-collapse: collapse; width: 100%; font-variant-numeric: tabular-nums; }
#gq-table th, #gq-table td { padding: 3px 6px; border-bottom: 1px solid #eee; text-align: right; white-space: nowrap; }
#gq-table th:nth-child(2), #gq-table td:nth-child(2) { text-align: left; }
#gq-table th { position: sticky; top: 0; background: #f0f1f5; cursor: pointer; user-select: none; }
#gq-table th.sorted-asc::after { content: " \\25B2"; font-size: 9px; }
#gq-table th.sorted-desc::after { content: " \\25BC"; font-size: 9px; }
#gq-table tbody tr { cursor: pointer; }
#gq-table tbody tr:hover { background: #f5f8ff; }
#gq-table tbody tr.selected { background: #ffe9a8; }
#gq-table td.bad { color: #a33; }
#gq-detail { padding: 6px 10px; border-top: 1px solid #dde; font-size: 12px; max-height: 30%; overflow: auto; }
#gq-warnings { color: #a33; font-size: 12px; padding: 0 10px; }
footer { padding: 6px 10px; border-top: 1px solid #dde; font-size: 11px; color: #667; }
#gq-surface-label { position: absolute; right: 8px; bottom: 6px; width: 28%; pointer-events: none; font-size: 12px; }
#gq-surface-label .title { white-space: nowrap; overflow: hidden; text-overflow: ellipsis; }
#gq-colourbar { height: 10px; border: 1px solid #889; margin: 2px 0; }
#gq-colourbar-labels { display: flex; justify-content: space-between; }
#gq-error { position: absolute; inset: 30% 10%; color: #a33; font-size: 15px; }
.gq-hint { position: absolute; left: 8px; bottom: 6px; color: #667; font-size: 11px; pointer-events: none; }
`;

function element(tag, attributes = {}, children = []) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
  }
  for (const c of children) e.appendChild(c);
  return e;
}

// ---- the table ---------------------------------------------------------------------------------

/// Columns: the grasp's own fields, then every metric field found in the results (known ones first).
function tableColumns(grasps) {
  const columns = [
    { key: '#', label: '#', value: (g) => g.index },
    { key: 'id', label: 'id', value: (g) => g.id },
    { key: 'contacts', label: 'n', value: (g) => g.contacts.length },
    { key: 'friction', label: 'mu', value: (g) => g.friction },
    { key: 'cone_edges', label: 'd', value: (g) => g.cone_edges },
  ];
  // The metrics of a `graspq eval` record worth a column (method, hull sizes, ranks are left out).
  const metrics = ['force_closure', 'q1', 'qows', 'qellipsoid', 'qtws', 'status', 'facets_built', 'time_us'];
  const found = new Set();
  for (const g of grasps) {
    if (g.result) for (const k of Object.keys(g.result)) found.add(k);
  }
  const keys = metrics.filter((k) => found.has(k));
  for (const k of keys) {
    columns.push({ key: k, label: k === 'force_closure' ? 'fc' : k, value: (g) => (g.result ? g.result[k] : undefined) });
  }
  return columns;
}

function compareValues(a, b) {
  const missingA = a === undefined || a === null, missingB = b === undefined || b === null;
  if (missingA || missingB) return missingA === missingB ? 0 : missingA ? 1 : -1;
  if (typeof a === 'string' || typeof b === 'string') return String(a).localeCompare(String(b), undefined, { numeric: true });
  return Number(a) - Number(b);
}

// ---- the 3-D scene -----------------------------------------------------------------------------

function meshGeometry(mesh) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(float32(mesh.vertices), 3));
  geometry.setIndex(new THREE.BufferAttribute(uint32(mesh.triangles), 1));
  geometry.computeVertexNormals();
  geometry.computeBoundingBox();
  geometry.computeBoundingSphere();
  return geometry;
}

/// A friction cone with its apex at the origin, opening along +y with half-angle atan(mu).
function coneGeometry(mu, height, edges) {
  const radius = height * mu;
  const segments = Math.max(24, edges);
  const geometry = new THREE.ConeGeometry(radius, height, segments, 1, true);
  geometry.rotateX(Math.PI);                 // apex down
  geometry.translate(0, height / 2, 0);      // apex at the origin
  return geometry;
}

function main() {
  const data = JSON.parse(document.getElementById('graspq-data').textContent);
  document.head.appendChild(element('style', { text: STYLE }));
  document.title = data.title || 'graspq view';

  const grasps = data.grasps.map((g, index) => ({ ...g, index }));
  const view = element('div', { id: 'gq-view' });
  const side = element('div', { id: 'gq-side' });
  document.body.appendChild(element('div', { id: 'gq-app' }, [view, side]));

  // Side panel: title, tools, table, details, footer.
  const header = element('header');
  header.appendChild(element('h1', { text: data.title || 'graspq view' }));
  const m = data.mesh;
  header.appendChild(element('div', { text: `${m.name}: ${m.vertex_count} vertices, ${m.triangle_count} triangles; ${grasps.length} grasp${grasps.length === 1 ? '' : 's'}${data.results ? `, results ${data.results}` : ''}` }));
  const tools = element('div', { id: 'gq-tools' });
  const checkbox = (id, label, checked) => {
    const input = element('input', { type: 'checkbox', id });
    input.checked = checked;
    tools.appendChild(element('label', {}, [input, document.createTextNode(' ' + label)]));
    return input;
  };
  const showAll = checkbox('gq-all', 'all contacts', true);
  const showCones = checkbox('gq-cones', 'cones', true);
  const showNormals = checkbox('gq-normals', 'normals', true);
  const showSurface = data.surface ? checkbox('gq-surface', 'I(u)', true) : null;
  const resetButton = element('button', { id: 'gq-reset', type: 'button', text: 'Reset view' });
  const pngButton = element('button', { id: 'gq-png', type: 'button', text: 'Save PNG' });
  tools.appendChild(resetButton);
  tools.appendChild(pngButton);
  header.appendChild(tools);
  side.appendChild(header);
  if (data.warnings && data.warnings.length) {
    side.appendChild(element('div', { id: 'gq-warnings' }, data.warnings.map((w) => element('div', { text: 'warning: ' + w }))));
  }
  const tableBox = element('div', { id: 'gq-table-box' });
  const table = element('table', { id: 'gq-table' });
  tableBox.appendChild(table);
  side.appendChild(tableBox);
  const detail = element('div', { id: 'gq-detail' });
  side.appendChild(detail);
  side.appendChild(element('footer', {
    text: `${data.generator || 'graspq'} · drawn with three.js ${THREE_VERSION} (r${THREE.REVISION}), MIT licence, © three.js authors`,
  }));
  view.appendChild(element('div', { class: 'gq-hint', text: 'drag: rotate · right-drag / shift-drag: pan · wheel: zoom' }));

  // A large mesh (bunny-70k) is drawn without multisampling and with Lambert shading, opaque: a
  // software renderer (SwiftShader, headless Chromium) spends most of a frame on those (docs/viewer.md).
  // ?fast and ?full in the page's address force either way.
  const large = (m.triangle_count > LARGE_MESH || /[?&]fast\b/.test(location.search)) && !/[?&]full\b/.test(location.search);

  // Renderer. preserveDrawingBuffer so that toDataURL (Save PNG, tests) reads the last frame.
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: !large, preserveDrawingBuffer: true });
  } catch (error) {
    view.appendChild(element('div', { id: 'gq-error', text: 'This browser cannot draw WebGL: ' + error.message }));
    window.graspqView = { error: String(error.message), frames: 0 };
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(BACKGROUND, 1);
  renderer.autoClear = false;
  view.insertBefore(renderer.domElement, view.firstChild);

  const scene = new THREE.Scene();
  const geometry = meshGeometry(m);
  const box = geometry.boundingBox;
  const size = box.getSize(new THREE.Vector3());
  const centre = box.getCenter(new THREE.Vector3());
  const diagonal = size.length() || 1;
  const surfaceMaterial = large
    ? new THREE.MeshLambertMaterial({ color: 0xb8bcc6, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 })
    : new THREE.MeshStandardMaterial({
      color: 0xb8bcc6, roughness: 0.75, metalness: 0.0, transparent: true, opacity: 0.92, side: THREE.DoubleSide,
      polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    });
  const object = new THREE.Mesh(geometry, surfaceMaterial);
  scene.add(object);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8088a0, 1.6));
  const camera = new THREE.PerspectiveCamera(35, 1, diagonal * 0.01, diagonal * 100);
  const headlight = new THREE.DirectionalLight(0xffffff, 1.6);
  headlight.position.set(0.3, 0.5, 1);
  camera.add(headlight);
  scene.add(camera);

  // Centre of mass: a small black cross.
  if (m.center_of_mass) {
    const c = new THREE.Vector3(...m.center_of_mass);
    const s = diagonal * 0.02;
    const points = [];
    for (const axis of [new THREE.Vector3(s, 0, 0), new THREE.Vector3(0, s, 0), new THREE.Vector3(0, 0, s)]) {
      points.push(c.clone().sub(axis), c.clone().add(axis));
    }
    const cross = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(points),
      new THREE.LineBasicMaterial({ color: 0x000000, depthTest: false }));
    cross.renderOrder = 3;
    scene.add(cross);
  }

  // Every grasp's contacts as small dim spheres (one instanced mesh), the selected grasp on top.
  const contactRadius = diagonal * 0.012;
  const sphere = new THREE.SphereGeometry(1, 16, 12);
  const allCount = grasps.reduce((n, g) => n + g.contacts.length, 0);
  const allContacts = new THREE.InstancedMesh(sphere, new THREE.MeshStandardMaterial({ color: 0x6a7a99, roughness: 0.6 }), Math.max(1, allCount));
  {
    const matrix = new THREE.Matrix4();
    let k = 0;
    for (const g of grasps) {
      for (const c of g.contacts) {
        matrix.makeScale(contactRadius * 0.6, contactRadius * 0.6, contactRadius * 0.6);
        matrix.setPosition(c.position[0], c.position[1], c.position[2]);
        allContacts.setMatrixAt(k++, matrix);
      }
    }
    allContacts.count = allCount;
    allContacts.instanceMatrix.needsUpdate = true;
  }
  scene.add(allContacts);

  const selectedGroup = new THREE.Group();
  scene.add(selectedGroup);
  const coneHeight = diagonal * 0.14;
  const arrowLength = diagonal * 0.12;

  function clearGroup(group) {
    for (const child of [...group.children]) {
      group.remove(child);
      child.traverse((o) => {
        if (o.geometry && o.geometry !== sphere) o.geometry.dispose();
        if (o.material) o.material.dispose();
      });
    }
  }

  function showGrasp(g) {
    clearGroup(selectedGroup);
    if (!g) return;
    const up = new THREE.Vector3(0, 1, 0);
    g.contacts.forEach((c, i) => {
      const colour = CONTACT_COLOURS[i % CONTACT_COLOURS.length];
      const p = new THREE.Vector3(...c.position);
      const ball = new THREE.Mesh(sphere, new THREE.MeshStandardMaterial({ color: colour, roughness: 0.4, emissive: colour, emissiveIntensity: 0.25 }));
      ball.scale.setScalar(contactRadius);
      ball.position.copy(p);
      ball.name = 'contact';
      selectedGroup.add(ball);
      // A faint copy drawn through the object, so that contacts on the far side stay visible.
      const ghost = new THREE.Mesh(sphere, new THREE.MeshBasicMaterial({ color: colour, transparent: true, opacity: 0.35, depthTest: false, depthWrite: false }));
      ghost.scale.setScalar(contactRadius);
      ghost.position.copy(p);
      ghost.renderOrder = 4;
      selectedGroup.add(ghost);
      if (!c.normal) return;
      const n = new THREE.Vector3(...c.normal).normalize();
      const arrow = new THREE.ArrowHelper(n, p, arrowLength, colour, arrowLength * 0.25, arrowLength * 0.12);
      arrow.name = 'normal';
      arrow.visible = showNormals.checked;
      selectedGroup.add(arrow);
      // The friction cone: apex at the contact, axis along the outward normal, half-angle atan(mu).
      // A frictionless contact has none: it pushes along the normal only.
      if (c.contact_model === 'frictionless') return;
      const cone = new THREE.Mesh(coneGeometry(g.friction, coneHeight, g.cone_edges),
        new THREE.MeshStandardMaterial({ color: colour, transparent: true, opacity: 0.28, side: THREE.DoubleSide, depthWrite: false }));
      cone.quaternion.setFromUnitVectors(up, n);
      cone.position.copy(p);
      cone.name = 'cone';
      cone.renderOrder = 2;
      cone.visible = showCones.checked;
      selectedGroup.add(cone);
    });
  }

  // The disturbance-force surface I(u) u (force space, origin-centred) in an inset viewport.
  let surfaceScene = null, surfaceCamera = null, surfaceRadius = 1;
  if (data.surface) {
    const s = data.surface;
    const sg = new THREE.BufferGeometry();
    sg.setAttribute('position', new THREE.BufferAttribute(float32(s.vertices), 3));
    sg.setAttribute('color', new THREE.BufferAttribute(uint8(s.colors), 3, true));
    sg.setIndex(new THREE.BufferAttribute(uint32(s.triangles), 1));
    sg.computeVertexNormals();
    sg.computeBoundingSphere();
    surfaceRadius = Math.max(sg.boundingSphere.center.length() + sg.boundingSphere.radius, 1e-12);
    surfaceScene = new THREE.Scene();
    surfaceScene.add(new THREE.Mesh(sg, new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide })));
    surfaceScene.add(new THREE.AxesHelper(surfaceRadius * 0.6));
    surfaceScene.add(new THREE.HemisphereLight(0xffffff, 0x999999, 2.2));
    surfaceCamera = new THREE.PerspectiveCamera(35, 1, surfaceRadius * 0.01, surfaceRadius * 100);
    // Colour bar: the same viridis as the PLY's colours, min I to max I.
    const stops = [];
    for (let i = 0; i <= 10; ++i) stops.push(`rgb(${viridis(i / 10).join(',')}) ${i * 10}%`);
    const label = element('div', { id: 'gq-surface-label' }, [
      element('div', { class: 'title', title: s.name, text: `disturbance-force surface I(u)${s.grasp ? ' of ' + s.grasp : ''}` }),
      element('div', { id: 'gq-colourbar', style: `background: linear-gradient(to right, ${stops.join(', ')})` }),
      element('div', { id: 'gq-colourbar-labels' }, [
        element('span', { text: formatNumber(s.min) }), element('span', { text: 'I(u)' }), element('span', { text: formatNumber(s.max) }),
      ]),
    ]);
    view.appendChild(label);
    if (showSurface) showSurface.addEventListener('change', () => { label.style.display = showSurface.checked ? '' : 'none'; requestRender(); });
  }

  const controls = new OrbitControls(camera, renderer.domElement);
  function resetCamera() {
    const distance = diagonal / (2 * Math.tan(THREE.MathUtils.degToRad(camera.fov / 2))) * 1.15;
    camera.position.copy(centre).add(new THREE.Vector3(0.55, 0.4, 1).normalize().multiplyScalar(distance));
    camera.up.set(0, 1, 0);
    controls.target.copy(centre);
    controls.update();
  }
  resetCamera();

  // Rendering on demand: the scene only changes when the camera, the selection or a toggle does.
  const state = { frames: 0, lastFrameMs: 0, selected: -1, ready: false, error: null };
  let pending = false;
  function render() {
    pending = false;
    const t0 = performance.now();
    const width = view.clientWidth, height = view.clientHeight;
    const canvas = renderer.domElement;
    if (canvas.width !== Math.floor(width * renderer.getPixelRatio()) || canvas.height !== Math.floor(height * renderer.getPixelRatio())) {
      renderer.setSize(width, height, false);
    }
    camera.aspect = width / Math.max(1, height);
    camera.updateProjectionMatrix();
    renderer.setScissorTest(false);
    renderer.setViewport(0, 0, width, height);
    renderer.clear();
    renderer.render(scene, camera);
    if (surfaceScene && (!showSurface || showSurface.checked)) {
      const w = Math.floor(width * 0.28), h = Math.floor(Math.min(height * 0.4, w));
      const x = width - w - 8, y = 52;
      renderer.setScissorTest(true);
      renderer.setScissor(x, y, w, h);
      renderer.setViewport(x, y, w, h);
      renderer.setClearColor(0xffffff, 1);
      renderer.clear();
      renderer.setClearColor(BACKGROUND, 1);
      // The inset turns with the main camera: same orientation, looking at the origin of force space.
      const direction = new THREE.Vector3().subVectors(camera.position, controls.target).normalize();
      surfaceCamera.position.copy(direction.multiplyScalar(surfaceRadius / Math.tan(THREE.MathUtils.degToRad(17.5)) * 1.05));
      surfaceCamera.up.copy(camera.up);
      surfaceCamera.lookAt(0, 0, 0);
      surfaceCamera.aspect = w / Math.max(1, h);
      surfaceCamera.updateProjectionMatrix();
      renderer.render(surfaceScene, surfaceCamera);
      renderer.setScissorTest(false);
    }
    state.frames += 1;
    state.lastFrameMs = performance.now() - t0;
    if (!state.ready) {
      state.ready = true;
      document.body.dataset.ready = '1';
    }
  }
  function requestRender() {
    if (!pending) {
      pending = true;
      requestAnimationFrame(render);
    }
  }
  controls.addEventListener('change', requestRender);
  window.addEventListener('resize', requestRender);
  new ResizeObserver(requestRender).observe(view);
  resetButton.addEventListener('click', () => { resetCamera(); requestRender(); });
  showAll.addEventListener('change', () => { allContacts.visible = showAll.checked; requestRender(); });
  for (const [input, name] of [[showCones, 'cone'], [showNormals, 'normal']]) {
    input.addEventListener('change', () => {
      selectedGroup.children.forEach((o) => { if (o.name === name) o.visible = input.checked; });
      requestRender();
    });
  }
  pngButton.addEventListener('click', () => {
    render();
    const link = element('a', { href: renderer.domElement.toDataURL('image/png'), download: (data.png_name || 'graspq-view') + '.png' });
    document.body.appendChild(link);
    link.click();
    link.remove();
  });

  // The table: sortable by any column, a click on a row selects that grasp.
  const columns = tableColumns(grasps);
  let order = grasps.map((_, i) => i);
  let sortKey = '#', sortDescending = false;
  const thead = element('thead');
  const headRow = element('tr');
  for (const column of columns) {
    const th = element('th', { 'data-key': column.key, text: column.label, title: 'sort by ' + column.key });
    th.addEventListener('click', () => {
      if (sortKey === column.key) sortDescending = !sortDescending;
      else { sortKey = column.key; sortDescending = ['q1', 'qows', 'qellipsoid', 'qtws', 'force_closure'].includes(column.key); }
      fillTable();
    });
    headRow.appendChild(th);
  }
  thead.appendChild(headRow);
  table.appendChild(thead);
  const tbody = element('tbody');
  table.appendChild(tbody);

  function fillTable() {
    const column = columns.find((c) => c.key === sortKey);
    order = grasps.map((_, i) => i).sort((a, b) => {
      const c = compareValues(column.value(grasps[a]), column.value(grasps[b]));
      return (sortDescending ? -c : c) || a - b;
    });
    for (const th of headRow.children) {
      th.className = th.dataset.key === sortKey ? (sortDescending ? 'sorted-desc' : 'sorted-asc') : '';
    }
    tbody.textContent = '';
    for (const i of order) {
      const g = grasps[i];
      const row = element('tr', { 'data-index': String(i), 'data-id': g.id });
      if (i === state.selected) row.className = 'selected';
      for (const c of columns) {
        const value = c.value(g);
        const td = element('td', { text: c.key === '#' ? String(value + 1) : formatNumber(value) });
        if ((c.key === 'status' && value && value !== 'ok') || (c.key === 'force_closure' && value === false)) td.className = 'bad';
        row.appendChild(td);
      }
      row.addEventListener('click', () => select(i));
      tbody.appendChild(row);
    }
  }

  function select(i) {
    state.selected = i;
    for (const row of tbody.children) row.classList.toggle('selected', Number(row.dataset.index) === i);
    const g = grasps[i];
    showGrasp(g);
    detail.textContent = '';
    if (g) {
      detail.appendChild(element('div', { text: `${g.id}: ${g.contacts.length} contacts, mu ${formatNumber(g.friction)}, d ${g.cone_edges}${g.contact_model && g.contact_model !== 'hard' ? `, ${g.contact_model} contacts` : ''}${g.line ? `, line ${g.line}` : ''}` }));
      g.contacts.forEach((c, k) => detail.appendChild(element('div', {
        text: `  contact ${k + 1}: position (${c.position.map(formatNumber).join(', ')}), normal ${c.normal ? '(' + c.normal.map(formatNumber).join(', ') + ')' : 'none'}${c.snapped_distance !== undefined ? ` (snapped ${formatNumber(c.snapped_distance)})` : ''}`,
        style: `color: #${CONTACT_COLOURS[k % CONTACT_COLOURS.length].toString(16).padStart(6, '0')}`,
      })));
      if (g.result && g.result.message) detail.appendChild(element('div', { text: g.result.message, class: 'bad' }));
      if (!g.result && data.results) detail.appendChild(element('div', { text: 'no result with this id in ' + data.results }));
    }
    requestRender();
  }

  fillTable();
  if (grasps.length) select(order[0]); else requestRender();

  // For tests and measurements: the state, selection, and a timed run of n frames with the camera
  // orbiting (each frame finished with gl.finish so that the GPU work is inside the time).
  window.graspqView = Object.assign(state, {
    select,
    grasps: grasps.length,
    measure(n = 60) {
      const gl = renderer.getContext();
      const start = camera.position.clone();
      const times = [];
      for (let k = 0; k < n; ++k) {
        camera.position.copy(start).sub(controls.target).applyAxisAngle(camera.up, (2 * Math.PI * k) / n).add(controls.target);
        camera.lookAt(controls.target);
        const t0 = performance.now();
        render();
        gl.finish();
        const pixel = new Uint8Array(4);
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
        times.push(performance.now() - t0);
      }
      camera.position.copy(start);
      camera.lookAt(controls.target);
      controls.update();
      render();
      times.sort((a, b) => a - b);
      return { frames: n, median_ms: times[Math.floor(n / 2)], p90_ms: times[Math.floor(n * 0.9)], max_ms: times[n - 1],
        triangles: m.triangle_count, width: renderer.domElement.width, height: renderer.domElement.height };
    },
  });
}

try {
  main();
} catch (error) {
  document.body.appendChild(element('pre', { id: 'gq-error', text: 'graspq view: ' + (error && error.stack || error) }));
  window.graspqView = { error: String(error && error.message || error), frames: 0 };
}
