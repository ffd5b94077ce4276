// denavit's viewer page: draws the scene the Python side describes and applies its states.
// Live: the scene from api/scene, states by long poll of api/state, slider moves POSTed to api/q
// (the Rust core computes every pose and readout). Static: all of it from window.DENAVIT_STATIC.
// World is z-up, metres. window.denavit reports progress (shown version, pending meshes, errors)
// for tests and scripts.
(function () {
  'use strict';
  var STATIC = window.DENAVIT_STATIC || null;
  var status = window.denavit = { shown: -1, pending: 0, errors: [], renders: 0, meshes: 0 };
  window.addEventListener('error', function (e) { status.errors.push(String(e.message)); });

  var desc, scene, camera, renderer, controls, R;
  var layers = {};          // name -> THREE.Group toggled by the checkboxes
  var frameNodes = [];      // one group per robot frame, carrying that frame's visuals
  var capsules = [], balls = [], jointArrows = [], frameAxes = [], lostArrows = [];
  var ellipsoid;
  var traj = null, trajRate = 30, trajStart = 0, playing = true, trajFrame = -1;
  var dragging = false, inflight = false, resend = false;

  function $(id) { return document.getElementById(id); }
  function mat4(a) { var m = new THREE.Matrix4(); m.set.apply(m, a); return m; }
  function fixed(o, m) { o.matrixAutoUpdate = false; o.matrix.copy(m); o.matrixWorldNeedsUpdate = true; }
  function fmt(x, n) {
    if (typeof x !== 'number') return String(x);
    n = n === undefined ? 4 : n;
    return (Math.abs(x) < 0.5 * Math.pow(10, -n) ? 0 : x).toFixed(n);  // no "-0.0"
  }
  // Page pixel (CSS px) of a world point, for tests: where the robot should appear.
  status.project = function (p) {
    var v = new THREE.Vector3(p[0], p[1], p[2]).project(camera), el = renderer.domElement;
    return [(v.x + 1) / 2 * el.clientWidth, (1 - v.y) / 2 * el.clientHeight];
  };

  function render() {
    if (!renderer) return;
    renderer.render(scene, camera);
    status.renders++;
  }

  function init() {
    R = desc.reach;
    var el = $('view');
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(el.clientWidth, el.clientHeight);
    renderer.setClearColor(0xf4f5f7);
    el.appendChild(renderer.domElement);
    scene = new THREE.Scene();
    camera = new THREE.PerspectiveCamera(40, el.clientWidth / el.clientHeight, 0.01 * R, 100 * R);
    camera.up.set(0, 0, 1);
    var c = new THREE.Vector3(desc.center[0], desc.center[1], desc.center[2]);
    camera.position.set(c.x + 1.9 * R, c.y + 1.4 * R, c.z + 0.9 * R);  // a sphere of radius R fits
    controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(c);
    controls.update();
    controls.addEventListener('change', render);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x556070, 0.85));
    var sun = new THREE.DirectionalLight(0xffffff, 0.55);
    sun.position.set(2 * R, -1 * R, 4 * R);
    scene.add(sun);
    var grid = new THREE.GridHelper(4 * R, 16, 0x9aa0aa, 0xd0d4da);
    grid.rotation.x = Math.PI / 2;
    scene.add(grid);
    scene.add(new THREE.AxesHelper(0.3 * R));
    ['meshes', 'skeleton', 'frames', 'axes', 'ellipsoid', 'lost'].forEach(function (n) {
      layers[n] = new THREE.Group();
      scene.add(layers[n]);
    });
    window.addEventListener('resize', function () {
      camera.aspect = el.clientWidth / el.clientHeight;
      camera.updateProjectionMatrix();
      renderer.setSize(el.clientWidth, el.clientHeight);
      render();
    });
    buildVisuals();
    buildSkeleton();
    buildMarkers();
    buildPanel();
  }

  // --- robot geometry ---
  function material(color) {
    var c = color || [0.72, 0.74, 0.78, 1];
    return new THREE.MeshPhongMaterial({ color: new THREE.Color(c[0], c[1], c[2]), opacity: c[3],
      transparent: c[3] < 1, shininess: 30 });
  }

  var meshCache = {};  // mesh index -> Promise of its bytes (a file drawn twice is read once)
  function meshBytes(g) {
    if (!(g.mesh in meshCache)) meshCache[g.mesh] = readMesh(g);
    return meshCache[g.mesh];
  }
  function readMesh(g) {
    if (STATIC) {
      var s = atob(STATIC.meshes[g.mesh]), b = new Uint8Array(s.length);
      for (var i = 0; i < s.length; i++) b[i] = s.charCodeAt(i);
      return Promise.resolve(b.buffer);
    }
    return fetch(g.url).then(function (r) {
      if (!r.ok) throw new Error('mesh ' + g.url + ': HTTP ' + r.status);
      return r.arrayBuffer();
    });
  }
  function parseMesh(g, buf, color) {
    if (g.format === 'stl') {
      var geom = new THREE.STLLoader().parse(buf);
      geom.computeVertexNormals();
      return new THREE.Mesh(geom, material(color));
    }
    var text = new TextDecoder().decode(buf);
    if (g.format === 'obj') {
      var obj = new THREE.OBJLoader().parse(text);
      obj.traverse(function (o) { if (o.isMesh) o.material = material(color); });
      return obj;
    }
    // COLLADA: the URDF places the file's own coordinates in the link frame, whatever its
    // up_axis says (as RViz draws it), so undo the loader's conversion to y-up; drop its lights.
    var dae = new THREE.ColladaLoader().parse(text, '').scene;
    dae.quaternion.set(0, 0, 0, 1);
    var lights = [];
    dae.traverse(function (o) { if (o.isLight || o.isCamera) lights.push(o); });
    lights.forEach(function (o) { o.parent.remove(o); });
    if (color) dae.traverse(function (o) { if (o.isMesh) o.material = material(color); });
    return dae;
  }

  function buildVisuals() {
    desc.frames.forEach(function () {
      var n = new THREE.Group();
      fixed(n, new THREE.Matrix4());
      layers.meshes.add(n);
      frameNodes.push(n);
    });
    desc.visuals.forEach(function (v) {
      var holder = new THREE.Group();
      fixed(holder, mat4(v.T));
      frameNodes[v.frame].add(holder);
      var g = v.geometry, o;
      if (g.type === 'box') o = new THREE.Mesh(new THREE.BoxBufferGeometry(g.size[0], g.size[1], g.size[2]), material(v.color));
      else if (g.type === 'sphere') o = new THREE.Mesh(new THREE.SphereBufferGeometry(g.radius, 24, 16), material(v.color));
      else if (g.type === 'cylinder') {
        var cg = new THREE.CylinderBufferGeometry(g.radius, g.radius, g.length, 24);
        cg.rotateX(Math.PI / 2);  // three's cylinders run along y, URDF's along z
        o = new THREE.Mesh(cg, material(v.color));
      }
      if (o) { holder.add(o); return; }
      holder.matrix.multiply(new THREE.Matrix4().makeScale(g.scale[0], g.scale[1], g.scale[2]));
      status.pending++;
      meshBytes(g).then(function (buf) {
        var o = parseMesh(g, buf, v.color);
        holder.add(o);
        status.meshes++;
      }).catch(function (e) {
        status.errors.push(String(e));
        warn('mesh of link ' + v.link + ' not drawn: ' + e);
      }).then(function () { status.pending--; render(); });
    });
  }

  function buildSkeleton() {
    var n = desc.dof + 1, r = 0.035 * R;
    var body = new THREE.MeshPhongMaterial({ color: 0xe07b39, shininess: 40 });
    var joint = new THREE.MeshPhongMaterial({ color: 0x3b5b92, shininess: 40 });
    var cyl = new THREE.CylinderBufferGeometry(r, r, 1, 20);
    var sph = new THREE.SphereBufferGeometry(1.3 * r, 20, 14);
    for (var i = 0; i < n; i++) {
      var c = new THREE.Mesh(cyl, body);
      layers.skeleton.add(c);
      capsules.push(c);
      var b = new THREE.Mesh(sph, joint);
      layers.skeleton.add(b);
      balls.push(b);
    }
  }

  function buildMarkers() {
    for (var j = 0; j < desc.dof; j++) {
      var a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.3 * R,
        desc.joints[j].type === 'prismatic' ? 0x1f9e4a : 0x7a2fbf, 0.06 * R, 0.03 * R);
      layers.axes.add(a);
      jointArrows.push(a);
    }
    desc.frames.forEach(function () {
      var ax = new THREE.AxesHelper(0.15 * R);
      fixed(ax, new THREE.Matrix4());
      layers.frames.add(ax);
      frameAxes.push(ax);
    });
    ellipsoid = new THREE.Mesh(new THREE.SphereBufferGeometry(1, 32, 18),
      new THREE.MeshPhongMaterial({ color: 0x2f80ed, transparent: true, opacity: 0.25, depthWrite: false }));
    ellipsoid.matrixAutoUpdate = false;
    layers.ellipsoid.add(ellipsoid);
    for (var k = 0; k < 6; k++) {
      var t = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.4 * R, 0xd62728, 0.08 * R, 0.04 * R);
      var w = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.4 * R, 0xe377c2, 0.08 * R, 0.04 * R);
      layers.lost.add(t);
      layers.lost.add(w);
      lostArrows.push([t, w]);
    }
  }

  // --- the panel ---
  function buildPanel() {
    var box = $('sliders');
    desc.joints.forEach(function (j, i) {
      var row = document.createElement('div');
      row.className = 'slider';
      var name = document.createElement('span');
      name.textContent = j.name;
      name.title = j.name + ' (' + j.type + ')';
      var s = document.createElement('input');
      s.type = 'range';
      s.min = j.lo; s.max = j.hi; s.step = 'any';  // no snapping of the values display(q) sets
      s.id = 'q' + i;
      s.disabled = !!STATIC;
      s.addEventListener('pointerdown', function () { dragging = true; });
      window.addEventListener('pointerup', function () { dragging = false; });
      s.addEventListener('input', function () { traj = null; $('play').hidden = true; showValue(i); sendQ(); });
      var out = document.createElement('output');
      out.id = 'v' + i;
      row.appendChild(name); row.appendChild(s); row.appendChild(out);
      box.appendChild(row);
    });
    var hasMeshes = desc.visuals.length > 0;
    $('show-meshes').checked = hasMeshes;
    $('show-meshes').disabled = !hasMeshes;
    $('show-skeleton').checked = !hasMeshes;
    [['show-meshes', 'meshes'], ['show-skeleton', 'skeleton'], ['show-frames', 'frames'], ['show-axes', 'axes'],
      ['show-ellipsoid', 'ellipsoid'], ['show-lost', 'lost']].forEach(function (p) {
      var box = $(p[0]);
      layers[p[1]].visible = box.checked;
      box.addEventListener('change', function () { layers[p[1]].visible = box.checked; render(); });
    });
    $('play-button').addEventListener('click', function () {
      playing = !playing;
      trajStart = performance.now() - trajFrame * 1000 / trajRate;
      $('play-button').textContent = playing ? 'pause' : 'play';
    });
    desc.warnings.forEach(warn);
  }
  function warn(text) {
    var d = document.createElement('div');
    d.textContent = text;
    $('warnings').appendChild(d);
  }
  function showValue(i) {
    var x = parseFloat($('q' + i).value);
    $('v' + i).textContent = desc.joints[i].type === 'prismatic' ? fmt(x, 3) + ' m' : fmt(x * 180 / Math.PI, 1) + '\u00b0';
  }

  function sendQ() {
    if (STATIC) return;
    if (inflight) { resend = true; return; }
    var q = desc.joints.map(function (j, i) { return parseFloat($('q' + i).value); });
    inflight = true;
    fetch('api/q', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ q: q }) })
      .then(function (r) { return r.json(); })
      .then(function (m) { if (m.error) warn(m.error); else receive(m); })
      .catch(function (e) { status.errors.push(String(e)); })
      .then(function () { inflight = false; if (resend) { resend = false; sendQ(); } });
  }

  // --- states ---
  function receive(m) {
    if (m.version <= status.shown) return;
    if (m.trajectory) {
      traj = m.trajectory; trajRate = m.rate; trajStart = performance.now(); trajFrame = -1; playing = true;
      $('play').hidden = false;
      $('play-button').textContent = 'pause';
      apply(traj[0], 0);
      status.shown = m.version;
      requestAnimationFrame(tick);
    } else {
      traj = null;
      $('play').hidden = true;
      apply(m.state);
      status.shown = m.version;
    }
  }

  function tick(now) {
    if (!traj) return;
    if (playing) {
      var k = Math.floor(Math.max(0, now - trajStart) * trajRate / 1000) % traj.length;
      if (k !== trajFrame) apply(traj[k], k);
    }
    requestAnimationFrame(tick);
  }

  function apply(s, k) {
    status.q = s.q;
    if (k !== undefined) { trajFrame = k; status.frame = k; $('frame').textContent = (k + 1) + ' / ' + traj.length; }
    s.frames.forEach(function (T, i) {
      var m = mat4(T);
      fixed(frameNodes[i], m);
      fixed(frameAxes[i], m);
    });
    var up = new THREE.Vector3(0, 1, 0);
    for (var i = 0; i < capsules.length; i++) {
      var g = s.segments.slice(6 * i, 6 * i + 6);
      var a = new THREE.Vector3(g[0], g[1], g[2]), b = new THREE.Vector3(g[3], g[4], g[5]);
      var d = b.clone().sub(a), L = d.length();
      capsules[i].visible = L > 1e-9;
      if (L > 1e-9) {
        capsules[i].position.copy(a).addScaledVector(d, 0.5);
        capsules[i].quaternion.setFromUnitVectors(up, d.normalize());
        capsules[i].scale.set(1, L, 1);
      }
      balls[i].position.copy(a);
    }
    s.joints.forEach(function (T, j) {
      var m = mat4(T), al = desc.axes_local[j];
      var o = new THREE.Vector3().setFromMatrixPosition(m);
      var axis = new THREE.Vector3(al[0], al[1], al[2]).transformDirection(m);
      jointArrows[j].position.copy(o);
      jointArrows[j].setDirection(axis);
    });
    var p = new THREE.Vector3(s.ee_position[0], s.ee_position[1], s.ee_position[2]);
    var E = s.ellipsoid, sc = desc.ellipsoid_scale, ax = E.axes;
    var r = E.radii.map(function (x) { return Math.max(x * sc, 2e-3 * R); });
    var M = new THREE.Matrix4().makeBasis(
      new THREE.Vector3(ax[0][0], ax[0][1], ax[0][2]).multiplyScalar(r[0]),
      new THREE.Vector3(ax[1][0], ax[1][1], ax[1][2]).multiplyScalar(r[1]),
      new THREE.Vector3(ax[2][0], ax[2][1], ax[2][2]).multiplyScalar(r[2]));
    M.setPosition(p);
    fixed(ellipsoid, M);
    lostArrows.forEach(function (pair, k) {
      var t = s.lost_directions[k];
      [0, 1].forEach(function (part) {
        var arrow = pair[part];
        var v = t ? new THREE.Vector3(t[3 * part], t[3 * part + 1], t[3 * part + 2]) : new THREE.Vector3();
        arrow.visible = v.length() > 1e-6;
        if (arrow.visible) { arrow.position.copy(p); arrow.setDirection(v.normalize()); }
      });
    });
    if (!dragging) s.q.forEach(function (x, i) { $('q' + i).value = x; showValue(i); });
    readouts(s);
    render();
  }

  function readouts(s) {
    var deg = 180 / Math.PI;
    var rows = [
      ['tool x y z (m)', s.ee_position.map(function (x) { return fmt(x, 4); }).join(' ')],
      ['roll pitch yaw (\u00b0)', s.ee_rpy.map(function (x) { return fmt(x * deg, 1); }).join(' ')],
      ['manipulability', fmt(s.manipulability, 5)],
      ['condition number', typeof s.condition_number !== 'number' ? s.condition_number :
        (s.condition_number < 1e6 ? fmt(s.condition_number, 1) : s.condition_number.toExponential(2))],
      ['rank', s.rank + ' of ' + s.singular_values.length],
      ['\u03c3 min', fmt(s.singular_values[s.singular_values.length - 1], 5)]
    ];
    var t = $('readouts');
    t.innerHTML = '';
    rows.forEach(function (r) {
      var tr = document.createElement('tr');
      var a = document.createElement('td'), b = document.createElement('td');
      a.textContent = r[0]; b.textContent = r[1];
      tr.appendChild(a); tr.appendChild(b); t.appendChild(tr);
    });
    var v = $('verdict');
    v.className = s.singular ? 'singular' : 'regular';
    v.textContent = s.singular ? 'singular: ' + s.kind : 'not singular';
    var ul = $('causes');
    ul.innerHTML = '';
    (s.singular ? s.causes : []).forEach(function (c) {
      var li = document.createElement('li');
      li.textContent = c;
      ul.appendChild(li);
    });
  }

  // --- start ---
  function poll(after) {
    fetch('api/state?after=' + after).then(function (r) { return r.json(); }).then(function (m) {
      receive(m);
      poll(Math.max(after, m.version));
    }).catch(function () { setTimeout(function () { poll(after); }, 1000); });
  }

  if (STATIC) {
    desc = STATIC.scene;
    init();
    receive(STATIC.message);
  } else {
    fetch('api/scene').then(function (r) { return r.json(); }).then(function (d) {
      desc = d;
      init();
      poll(-1);
    }).catch(function (e) { status.errors.push(String(e)); });
  }
})();
