// The report's page logic (docs/report.md): summary tables, the WebGL viewer, gallery and charts.
// Data come from data.js (window.TERRAINFO_DATA) because file:// pages cannot fetch() files.
'use strict';
(function () {
  const D = window.TERRAINFO_DATA;
  const meta = D.meta;
  const $ = (id) => document.getElementById(id);

  function decode(name) {
    const b = D.buffers[name];
    const bin = atob(b.base64);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    if (b.type === 'u8') return bytes;
    return b.type === 'u32' ? new Uint32Array(bytes.buffer) : new Float32Array(bytes.buffer);
  }
  const esc = (t) => String(t).replace(/[&<>"']/g, (c) => '&#' + c.charCodeAt(0) + ';');
  function fmt(v) {
    if (v === null || v === undefined) return '—';
    if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toPrecision(5);
    return String(v);
  }

  // ---- run summary -------------------------------------------------------------------------
  function summary() {
    const c = meta.channel, inp = c.input || {};
    const rows = [
      ['input', inp.dem || inp.mesh || '—'], ['CRS', inp.crs_name || '—'],
      ['frame', c.frame ? c.frame.description : '—'],
      ['origin', c.frame ? c.frame.origin.join(', ') : '—'],
      ['view set', c.view_set ? c.view_set.spec : '—'], ['views used', c.views],
      ['area mode', c.area_mode], ['resolution (px)', c.resolution], ['triangles', c.triangles],
      ['seen triangles', c.seen_triangles],
      ['I(V;Z) (bits)', c.mutual_information_bits], ['H(V) (bits)', c.entropy_views_bits],
      ['H(Z) (bits)', c.entropy_triangles_bits],
      ['time: import (s)', c.seconds_import], ['time: pass 1 (s)', c.seconds_pass1],
      ['time: pass 2 (s)', c.seconds_pass2], ['time: write (s)', c.seconds_write], ['time: total (s)', c.seconds]];
    if (meta.enhance) rows.push(['enhance', meta.enhance.measure + ', ' + meta.enhance.mode + ', power ' +
      meta.enhance.power + ', weight ' + meta.enhance.weight + ' (' + fmt(meta.enhance.seconds) + ' s)']);
    if (meta.bestviews) {
      const s = meta.bestviews.summary;
      rows.push(['best views', fmt(s.selected) + ' selected (' + s.score + ', ' + s.criterion +
        '), coverage ' + fmt(s.final_coverage) + ' (' + fmt(s.seconds) + ' s)']);
    }
    $('summary-table').innerHTML = rows.map((r) => '<tr><th>' + r[0] + '</th><td>' + esc(fmt(r[1])) + '</td></tr>').join('');
    $('subtitle').textContent = (inp.dem || inp.mesh || '') + ' · terrainfo ' + meta.terrainfo_version;
    const links = [].concat(meta.channel_files || [], meta.enhance_files || [], meta.bestviews_files || []);
    $('file-list').innerHTML = links.map((l) => '<li><a href="' + esc(encodeURI(l.href)) + '">' + esc(l.href.replace('file://', '')) + '</a></li>').join('');
  }

  // ---- viewer ------------------------------------------------------------------------------
  const api = { ready: false, errors: [], timings: {} };
  const mark = (what) => { api.timings[what] = Math.round(performance.now()); };
  window.terrainfoViewer = api;

  function viewer() {
    const THREE = window.THREE;
    const canvas = $('canvas');
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true,
                                               logarithmicDepthBuffer: true });
    renderer.setClearColor(0xeef2f5);
    const scene = new THREE.Scene();
    mark('start');
    const pos = decode('positions'), idx = decode('indices');
    const s = { i1: decode('s_i1'), i2: decode('s_i2'), i3: decode('s_i3') };
    if (D.buffers.s_obscurance) s.obscurance = decode('s_obscurance');
    // The model's own colours per vertex (sRGB bytes, alpha 0 = none), docs/report.md.
    const rgba = D.buffers.base_rgba ? decode('base_rgba') : null;
    let render = () => {};  // set once the camera exists
    const obsOption = document.querySelector('#mode option[value="obscurance"]');
    if (s.obscurance) { obsOption.disabled = false; obsOption.textContent = 'obscurance'; }
    const srgbToLinear = (c) => (c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4));
    const lut = new Float32Array(256).map((_, k) => srgbToLinear(k / 255));
    let useTexture = !!rgba;
    const nv = pos.length / 3;
    const geom = new THREE.BufferGeometry();
    geom.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    geom.setIndex(new THREE.BufferAttribute(idx, 1));
    mark('decoded');
    geom.computeVertexNormals();
    geom.computeBoundingSphere();
    const colors = new Float32Array(nv * 3);
    geom.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    // A textured model within the viewer's budget keeps its UVs: one material per texture image
    // (data: URLs, which WebGL accepts from a file:// page), the rest with per-vertex colours.
    const tm = meta.textured_mesh;
    const texturedVertex = tm ? decode('textured') : null;
    const plain = new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide });
    const maps = [];
    let material = plain;
    api.texturesReady = !tm;
    if (tm) {
      geom.setAttribute('uv', new THREE.BufferAttribute(decode('uv'), 2));
      let pending = tm.textures.length;
      const loader = new THREE.TextureLoader();
      const texMaterials = tm.textures.map((t) => {
        const tex = loader.load('data:' + t.mime + ';base64,' + D.buffers[t.buffer].base64, () => {
          if (--pending === 0) api.texturesReady = true;
          render();
        });
        tex.colorSpace = THREE.SRGBColorSpace;
        tex.anisotropy = 4;
        maps.push(tex);
        return new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide, map: tex });
      });
      material = texMaterials.concat([plain]);
      for (const [first, count, t] of tm.groups) geom.addGroup(3 * first, 3 * count, t < 0 ? tm.textures.length : t);
      if (!pending) api.texturesReady = true;
    }
    let mapsOn = !!tm;
    function setMaps(on) {
      if (!tm || on === mapsOn) return;
      mapsOn = on;
      material.forEach((m, k) => { if (k < maps.length) { m.map = on ? maps[k] : null; m.needsUpdate = true; } });
    }
    const model = new THREE.Mesh(geom, material);
    scene.add(model);
    scene.add(new THREE.AmbientLight(0xffffff, 0.9));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(-1, 1, 1.4);
    scene.add(sun);
    const centre = geom.boundingSphere.center.clone(), radius = geom.boundingSphere.radius;
    geom.computeBoundingBox();
    const zlo = geom.boundingBox.min.z, zhi = geom.boundingBox.max.z;
    const bc = meta.base_colours;
    $('mesh-note').textContent = (bc ? 'Original texture: ' + (bc.kind === 'orthophoto' ? 'the orthophoto ' + bc.orthophoto
      : 'the model\'s ' + bc.kind) + (tm ? ' (' + tm.textures.length + ' image' + (tm.textures.length > 1 ? 's' : '') +
      ', at most 4096 texels a side). ' : ', as vertex colours (each triangle\'s mean colour). ') : 'The model has no texture: a height tint. ') +
      (meta.obscurance ? 'Obscurance: ' + meta.obscurance.rays_per_triangle + ' rays per triangle, d_max ' +
       meta.obscurance.max_distance_m.toPrecision(4) + ' m. ' : '') +
      'Viewer: ' + meta.mesh.viewer_triangles + ' triangles' +
      (meta.mesh.decimated ? ' (decimated by vertex clustering from ' + meta.mesh.triangles +
       ', cell ' + meta.mesh.cell_size_m.toPrecision(3) + ' m; the full-resolution files are linked below)'
                           : ' (full resolution)') + '.';

    // Base colour: the model's own texture (as vertex colours, made linear for three.js), else a
    // hypsometric tint; both shaded by the light.
    function base(k) {
      if (mapsOn && texturedVertex[k]) return [1, 1, 1];  // the texture map gives the colour
      if (useTexture && rgba[4 * k + 3]) return [lut[rgba[4 * k]], lut[rgba[4 * k + 1]], lut[rgba[4 * k + 2]]];
      const t = zhi > zlo ? (pos[3 * k + 2] - zlo) / (zhi - zlo) : 0.5;
      return [0.45 + 0.4 * t, 0.6 + 0.25 * t, 0.35 + 0.55 * t];
    }
    const e = meta.enhance || {};
    if (e.power) $('power').value = e.power;
    if (e.weight !== undefined) $('weight').value = e.weight;
    // The enhanced blend with enhance's measure (obscurance included when it was that).
    const enhanceMeasure = (e.measure && s[e.measure]) ? e.measure : 'i2';
    function paint() {
      const mode = $('mode').value, power = Number($('power').value), w = Number($('weight').value);
      setMaps(useTexture && (mode === 'original' || mode === 'enhanced'));
      $('power-value').textContent = power; $('weight-value').textContent = w;
      $('weight-label').style.opacity = mode === 'enhanced' ? 1 : 0.4;
      for (let k = 0; k < nv; ++k) {
        let c;
        if (mode === 'original') c = base(k);
        else if (mode === 'enhanced') {
          const g = Math.pow(1 - s[enhanceMeasure][k], power), b = base(k), f = (1 - w) + w * g;
          c = [b[0] * f, b[1] * f, b[2] * f];
        } else { const g = Math.pow(1 - s[mode][k], power); c = [g, g, g]; }
        colors[3 * k] = c[0]; colors[3 * k + 1] = c[1]; colors[3 * k + 2] = c[2];
      }
      geom.attributes.color.needsUpdate = true;
      render();
    }

    // Viewpoints as points coloured by a viewpoint measure (blue = low, red = high).
    const vp = decode('viewpoints');
    const vmeas = meta.viewpoints.measures;
    $('view-measure').innerHTML = Object.keys(vmeas).map((m) => '<option>' + m + '</option>').join('');
    const vgeom = new THREE.BufferGeometry();
    vgeom.setAttribute('position', new THREE.BufferAttribute(vp, 3));
    const vcol = new Float32Array(vp.length);
    vgeom.setAttribute('color', new THREE.BufferAttribute(vcol, 3));
    const points = new THREE.Points(vgeom, new THREE.PointsMaterial({ size: 6, sizeAttenuation: false, vertexColors: true }));
    points.visible = false;
    scene.add(points);
    let farthest = radius;
    for (let k = 0; k < vp.length / 3; ++k) {
      farthest = Math.max(farthest, Math.hypot(vp[3 * k] - centre.x, vp[3 * k + 1] - centre.y, vp[3 * k + 2] - centre.z));
    }
    function paintViews() {
      const v = vmeas[$('view-measure').value];
      const finite = v.filter((x) => x !== null);
      const lo = Math.min(...finite), hi = Math.max(...finite);
      for (let k = 0; k < v.length; ++k) {
        const t = v[k] === null ? 0 : (hi > lo ? (v[k] - lo) / (hi - lo) : 0.5);
        vcol[3 * k] = t; vcol[3 * k + 1] = 0.2; vcol[3 * k + 2] = 1 - t;
      }
      vgeom.attributes.color.needsUpdate = true;
      points.visible = $('show-views').checked;
      render();
    }

    // Best views as frusta: apex at the camera centre, looking at the bounding sphere's centre,
    // field of view 2 asin(1/d) as the generated view sets use (docs/viewsets.md).
    const vs = meta.channel.view_set || {};
    const o = meta.channel.frame ? meta.channel.frame.origin : [0, 0, 0];
    const target = vs.bounding_sphere ? new THREE.Vector3(...vs.bounding_sphere.center) : centre.clone();
    const halfFov = Math.asin(1 / Math.max(1.0001, vs.distance_factor || 3));
    const frusta = [];
    const best = meta.bestviews && !meta.bestviews.compare ? meta.bestviews.sets[0].views : [];
    const frustumGroup = new THREE.Group();
    scene.add(frustumGroup);
    // With the channel's cameras.json: the real pose (axis R row 3, image corners through the
    // intrinsics, so photo frusta are right); without it, aimed at the centre.
    const cams = meta.cameras;
    best.forEach((b, i) => {
      const apex = new THREE.Vector3(vp[3 * b.view], vp[3 * b.view + 1], vp[3 * b.view + 2]);
      const cam = cams ? cams[b.view] : null;
      let dir, corners, c0;
      const len = 0.25 * apex.distanceTo(target);
      if (cam) {
        const R = cam.R;  // row-major world -> camera: world = Rᵀ·camera
        const toWorld = (x, y, z) => new THREE.Vector3(R[0] * x + R[3] * y + R[6] * z, R[1] * x + R[4] * y + R[7] * z,
                                                       R[2] * x + R[5] * y + R[8] * z);
        dir = toWorld(0, 0, 1).normalize();
        c0 = apex.clone().addScaledVector(dir, len);
        corners = [[0, 0], [cam.width, 0], [cam.width, cam.height], [0, cam.height]].map(([u, v]) =>
          apex.clone().addScaledVector(toWorld((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1), len));
      } else {
        dir = target.clone().sub(apex).normalize();
        const half = len * Math.tan(halfFov);
        const up = Math.abs(dir.z) > 0.99 ? new THREE.Vector3(0, 1, 0) : new THREE.Vector3(0, 0, 1);
        const right = dir.clone().cross(up).normalize(), up2 = right.clone().cross(dir).normalize();
        c0 = apex.clone().addScaledVector(dir, len);
        corners = [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([a, q]) =>
          c0.clone().addScaledVector(right, a * half).addScaledVector(up2, q * half));
      }
      const p = [apex, ...corners];
      const g = new THREE.BufferGeometry().setFromPoints(p);
      g.setIndex([0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 1, 2, 3, 1, 3, 4]);
      const colour = new THREE.Color().setHSL(0.08 + 0.6 * i / Math.max(1, best.length), 0.9, 0.5);
      const mesh = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: colour, transparent: true, opacity: 0.35, side: THREE.DoubleSide }));
      mesh.userData.index = i;
      const lines = new THREE.LineSegments(new THREE.EdgesGeometry(g), new THREE.LineBasicMaterial({ color: colour }));
      frustumGroup.add(mesh, lines);
      // The jump looks along the axis, at the point nearest the model's centre, with the
      // photo's vertical field of view.
      const aim = apex.clone().addScaledVector(dir, Math.max(1e-6 * len, target.clone().sub(apex).dot(dir)));
      const fov = cam ? 2 * Math.atan(cam.height / 2 / cam.fy) * 180 / Math.PI : 2 * halfFov * 180 / Math.PI;
      frusta.push({ mesh, lines, apex, aim, fov, centroid: apex.clone().lerp(c0, 0.6), view: b });
    });

    // Camera and a small orbit control (drag: rotate about the target, wheel: zoom).
    const camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, 1, 1e7);
    const orbit = { target: centre.clone(), dist: 2.6 * radius, az: -0.6, el: 0.9 };
    function place() {
      camera.position.set(orbit.target.x + orbit.dist * Math.cos(orbit.el) * Math.cos(orbit.az),
                          orbit.target.y + orbit.dist * Math.cos(orbit.el) * Math.sin(orbit.az),
                          orbit.target.z + orbit.dist * Math.sin(orbit.el));
      camera.up.set(0, 0, 1);
      camera.lookAt(orbit.target);
      camera.near = Math.max(1e-3, orbit.dist * 1e-4);
      camera.far = 4 * (orbit.dist + farthest);
      camera.updateProjectionMatrix();
      render();
    }
    render = () => renderer.render(scene, camera);
    function setCamera(f) {
      const d = f.apex.clone().sub(f.aim);
      orbit.target = f.aim.clone();
      orbit.dist = d.length();
      orbit.az = Math.atan2(d.y, d.x);
      orbit.el = Math.asin(Math.max(-1, Math.min(1, d.z / orbit.dist)));
      camera.fov = f.fov;
      place();
    }
    // At a view's camera its own frustum would fill the picture: hide it until the camera moves.
    function showFrusta(except) { frusta.forEach((f, k) => { f.mesh.visible = f.lines.visible = k !== except; }); }
    function jump(i) { showFrusta(i); setCamera(frusta[i]); }
    let drag = null, moved = false;
    canvas.addEventListener('pointerdown', (ev) => { drag = [ev.clientX, ev.clientY]; moved = false; });
    window.addEventListener('pointerup', (ev) => {
      if (drag && !moved) pick(ev);
      drag = null;
    });
    canvas.addEventListener('pointermove', (ev) => {
      if (!drag) return;
      const dx = ev.clientX - drag[0], dy = ev.clientY - drag[1];
      if (Math.abs(dx) + Math.abs(dy) > 2) moved = true;
      showFrusta(-1);
      orbit.az -= dx * 0.008;
      orbit.el = Math.max(-1.5, Math.min(1.55, orbit.el + dy * 0.008));
      drag = [ev.clientX, ev.clientY];
      place();
    });
    canvas.addEventListener('wheel', (ev) => { ev.preventDefault(); orbit.dist *= Math.exp(ev.deltaY * 0.001); place(); }, { passive: false });
    const raycaster = new THREE.Raycaster();
    function pick(ev) {
      if (!$('show-frusta').checked || !frusta.length) return;
      const r = canvas.getBoundingClientRect();
      const ndc = new THREE.Vector2((ev.clientX - r.left) / r.width * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
      raycaster.setFromCamera(ndc, camera);
      const hit = raycaster.intersectObjects(frusta.map((f) => f.mesh), false)[0];
      if (hit) jump(hit.object.userData.index);
    }
    function overview() {
      showFrusta(-1); orbit.target = centre.clone(); orbit.dist = 2.2 * farthest; camera.fov = 40; place();
    }
    function reset() { showFrusta(-1); orbit.target = centre.clone(); orbit.dist = 2.6 * radius; orbit.az = -0.6; orbit.el = 0.9; camera.fov = 40; place(); }

    $('mode').addEventListener('change', paint);
    $('power').addEventListener('input', paint);
    $('weight').addEventListener('input', paint);
    $('show-views').addEventListener('change', paintViews);
    $('view-measure').addEventListener('change', paintViews);
    $('show-frusta').addEventListener('change', () => { frustumGroup.visible = $('show-frusta').checked; render(); });
    $('overview').addEventListener('click', overview);
    $('reset').addEventListener('click', reset);
    if (meta.enhance) $('mode').value = 'enhanced';
    paintViews();
    paint();
    place();
    mark('first_frame');

    // For the gallery (below): each best view drawn from its camera into an image.
    function snapshots(fn) {
      const saved = { ...orbit, fov: camera.fov };
      frustumGroup.visible = false;
      try {
        return fn((i) => { setCamera(frusta[i]); return canvas.toDataURL('image/png'); });
      } finally {
        frustumGroup.visible = $('show-frusta').checked;
        Object.assign(orbit, saved); camera.fov = saved.fov; place();
      }
    }

    Object.assign(api, {
      setMode(m) { $('mode').value = m; paint(); },
      setTexture(on) { useTexture = on && !!rgba; paint(); },
      hasTexture: () => !!rgba,
      hasTextureMaps: () => !!tm,
      hasObscurance: () => !!s.obscurance,
      overview, reset, jump, render,
      frustumCount: () => frusta.length,
      frustumScreenPoint(i) {
        const p = frusta[i].centroid.clone().project(camera), r = canvas.getBoundingClientRect();
        return { x: r.left + (p.x + 1) / 2 * r.width, y: r.top + (1 - p.y) / 2 * r.height };
      },
      cameraPosition: () => camera.position.toArray(),
      viewPosition: (i) => frusta[i].apex.toArray(),
    });
    return { snapshots, jump: (i) => { jump(i); canvas.scrollIntoView(); } };
  }

  // ---- gallery -----------------------------------------------------------------------------
  // Each best view in rank order: terrainfo bestviews' own offscreen render when there is one, else
  // the viewer's render from that camera (when three.js is there); a click jumps the viewer there.
  // After the first frame, so that the page shows the model first.
  function gallery(view) {
    const bv = meta.bestviews;
    const best = bv && !bv.compare ? bv.sets[0].views : [];
    const box = $('gallery');
    const draw = (shot) => best.forEach((v, i) => {
      const own = (bv.renders || {})[String(v.rank)];
      const src = own || (shot ? shot(i) : null);
      const fig = document.createElement('figure');
      fig.innerHTML = (src ? '<img alt="view ' + esc(v.name) + '" src="' + esc(src) + '">'
                           : '<div class="no-render">no render (no 3-D viewer)</div>') +
        '<figcaption>#' + v.rank + ' ' + esc(v.name) + '<br>gain ' + fmt(v.gain) + ', coverage ' + fmt(v.coverage) + '</figcaption>';
      if (view) fig.addEventListener('click', () => view.jump(i));
      box.appendChild(fig);
    });
    if (view) view.snapshots(draw); else draw(null);
    api.galleryCount = () => box.querySelectorAll('figure').length;
    api.bestCount = () => best.length;
    mark('gallery');
    api.galleryReady = true;
  }

  // ---- charts ------------------------------------------------------------------------------
  function charts() {
    const Chart = window.Chart;
    api.chartCount = 0;
    const bv = meta.bestviews;
    if (bv) {
      const palette = [['#c0392b', '#e59866'], ['#2471a3', '#85c1e9']];
      const datasets = [];
      bv.sets.forEach((s, k) => {
        datasets.push({ label: 'gain (' + s.label + ')', data: s.views.map((v) => ({ x: v.rank, y: v.gain })), borderColor: palette[k][0], yAxisID: 'y' });
        datasets.push({ label: 'coverage (' + s.label + ')', data: s.views.map((v) => ({ x: v.rank, y: v.coverage })), borderColor: palette[k][1], yAxisID: 'y2', borderDash: [5, 3] });
      });
      api.chartCount++;
      new Chart($('gain-chart'), { type: 'line', data: { datasets }, options: { animation: false, parsing: true,
        scales: { x: { type: 'linear', title: { display: true, text: 'rank' } },
                  y: { title: { display: true, text: 'gain' } },
                  y2: { position: 'right', min: 0, max: 1, title: { display: true, text: 'coverage' } } } } });
      $('bestviews-note').textContent = bv.compare ? 'Two view sets compared (terrainfo bestviews --compare).' :
        (Object.keys(bv.renders || {}).length ? 'Gallery: the renders of terrainfo bestviews (click one to jump there).'
                                                : 'Gallery rendered in the browser from each selected camera.');
    } else {
      $('bestviews').innerHTML += '<p>No --bestviews folder was given.</p>';
    }
    const box = $('histograms');
    for (const [name, h] of Object.entries(meta.histograms)) {
      if (h.lo === null) continue;
      const div = document.createElement('div'); div.className = 'chart';
      const c = document.createElement('canvas'); div.appendChild(c); box.appendChild(div);
      const w = (h.hi - h.lo) / h.counts.length;
      api.chartCount++;
      new Chart(c, { type: 'bar', data: { labels: h.counts.map((_, k) => (h.lo + (k + 0.5) * w).toPrecision(3)),
        datasets: [{ label: name + ' (triangles per bin)', data: h.counts, backgroundColor: '#5d6d7e' }] },
        options: { animation: false, plugins: { legend: { display: true } } } });
    }
  }

  function rasters() {
    const im = meta.dem_images;
    if (!im) { $('rasters').innerHTML += '<p>Not a DEM input (or the DEM is no longer there).</p>'; return; }
    $('raster-grid').innerHTML = [['hillshade', im.hillshade], ['I1 (grey, power 4)', im.i1], ['I2 (grey, power 4)', im.i2], ['I3 (grey, power 4)', im.i3]]
      .map(([t, f]) => '<figure><img src="' + f + '" alt="' + t + '"><figcaption>' + t + '</figcaption></figure>').join('');
  }

  summary();
  rasters();
  // Each part runs with what it needs: the viewer with three.js, the charts with Chart.js, the
  // gallery with either its offscreen renders or the viewer.
  const missing = [window.THREE ? null : 'three.js', window.Chart ? null : 'Chart.js'].filter((x) => x);
  let view = null;
  if (window.THREE) {
    view = viewer();
  } else {
    $('mesh-note').innerHTML = '<span class="warning">three.js was not in this report\'s lib/ folder; no 3-D viewer.</span>';
  }
  if (window.Chart) {
    charts();
  } else {
    $('histograms').innerHTML = '<p class="warning">Chart.js was not in this report\'s lib/ folder; no charts.</p>';
  }
  api.missingLibraries = missing;
  setTimeout(() => gallery(view), 0);
  api.ready = true;
})();
