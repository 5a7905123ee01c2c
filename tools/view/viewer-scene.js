/* vertebra-view, module 3 of 6 (scene): the three.js scene: robot links
 * (URDF primitives, meshes from viewer-meshes.js, or their fallbacks), the
 * terrain surface with its grid, the CoM path, footholds and contact-force
 * arrows, the camera and its orbit controls. Adds VV.scene3d.
 *
 * Render cost on software WebGL (SwiftShader, measured with
 * vertebra-view-browser.py probe --play) grows with draw calls and line
 * triangles, so: the robot is one skinned mesh (one draw call), flat terrain
 * cells are merged, the terrain grid is a texture
 * (no line objects), all footholds are one mesh, no MSAA, no shadows, at most
 * 1.5 device pixels per CSS pixel.
 */
/* global THREE */
(function (VV) {
  'use strict';

  var data = VV.data;
  var state = VV.state;
  var T = VV.T;
  var frames = data.frames;
  var nFrames = frames.t.length;

  var canvas = document.getElementById('scene-canvas');
  var renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: false });
  var baseRatio = Math.min(window.devicePixelRatio || 1, 1.5);
  renderer.setPixelRatio(baseRatio);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdfe7ef);
  var camera = new THREE.PerspectiveCamera(45, 1, 0.05, 200);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x556070, 0.75));
  var sun = new THREE.DirectionalLight(0xffffff, 0.65);
  sun.position.set(2, -3, 6);
  scene.add(sun);

  function tag(obj, category) {
    obj.userData.category = category;
    return obj;
  }

  // ------------------------------------------------------------ robot links
  // One bone per drawn body, posed each frame. All solid link geometry
  // (primitives and meshes, baked into their body frame, colour per vertex)
  // is one skinned mesh, each vertex bound to its body's bone with weight 1:
  // one draw call for the whole robot (translucent collision shapes a second).
  var shapes = data.visuals.shapes;
  var bones = frames.poses.map(function () {
    var bone = tag(new THREE.Bone(), 'robot');
    scene.add(bone);
    return bone;
  });

  function colorOf(rgba) {
    return new THREE.Color(rgba[0], rgba[1], rgba[2]);
  }

  // A primitive (box, sphere, cylinder) or bone-line shape in its link frame.
  function primitive(g, mat) {
    if (g.type === 'box') {
      return new THREE.Mesh(new THREE.BoxBufferGeometry(g.size[0], g.size[1], g.size[2]), mat);
    }
    if (g.type === 'sphere') {
      return new THREE.Mesh(new THREE.SphereBufferGeometry(g.radius, 16, 12), mat);
    }
    if (g.type === 'cylinder') {
      var cyl = new THREE.CylinderBufferGeometry(g.radius, g.radius, g.length, 20);
      cyl.rotateX(Math.PI / 2);  // three.js cylinders run along y, URDF ones along z
      return new THREE.Mesh(cyl, mat);
    }
    var pts = [];
    g.ends.forEach(function (e) {
      pts.push(new THREE.Vector3(0, 0, 0), new THREE.Vector3(e[0], e[1], e[2]));
    });
    return new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(pts),
      new THREE.LineBasicMaterial({ color: 0x333333 }));
  }

  function place(obj, pose) {
    obj.position.set(pose[0], pose[1], pose[2]);
    obj.quaternion.set(pose[3], pose[4], pose[5], pose[6]);
  }

  // Triangles (non-indexed) gathered for one skinned mesh.
  function Part() {
    this.pos = [];
    this.nor = [];
    this.col = [];
    this.bone = [];
  }
  // Adds every mesh under obj (placed in body frame `body`) to the part.
  Part.prototype.add = function (obj, body) {
    var self = this;
    obj.updateMatrixWorld(true);
    obj.traverse(function (o) {
      if (!o.isMesh) {
        return;
      }
      var g = o.geometry.index ? o.geometry.toNonIndexed() : o.geometry.clone();
      g.applyMatrix(o.matrixWorld);
      if (!g.getAttribute('normal')) {
        g.computeVertexNormals();
      }
      var p = g.getAttribute('position');
      var n = g.getAttribute('normal');
      var c = o.material && o.material.color ? o.material.color : new THREE.Color(0.7, 0.7, 0.7);
      for (var i = 0; i < p.count; i++) {
        self.pos.push(p.getX(i), p.getY(i), p.getZ(i));
        self.nor.push(n.getX(i), n.getY(i), n.getZ(i));
        self.col.push(c.r, c.g, c.b);
        self.bone.push(body, 0, 0, 0);
      }
    });
  };
  Part.prototype.build = function (material) {
    if (!this.pos.length) {
      return null;
    }
    var nv = this.pos.length / 3;
    var geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.Float32BufferAttribute(this.pos, 3));
    geo.setAttribute('normal', new THREE.Float32BufferAttribute(this.nor, 3));
    geo.setAttribute('color', new THREE.Float32BufferAttribute(this.col, 3));
    geo.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(this.bone, 4));
    var w = new Float32Array(4 * nv);
    for (var i = 0; i < nv; i++) {
      w[4 * i] = 1;
    }
    geo.setAttribute('skinWeight', new THREE.BufferAttribute(w, 4));
    var mesh = tag(new THREE.SkinnedMesh(geo, material), 'robot');
    mesh.bind(new THREE.Skeleton(bones), new THREE.Matrix4());
    mesh.frustumCulled = false;  // its bounds are those of the bind pose, at the origin
    scene.add(mesh);
    VV.robotTriangles = (VV.robotTriangles || 0) + nv / 3;
    return mesh;
  };

  var solid = new Part();
  var translucent = new Part();
  shapes.forEach(function (s) {
    var g = s.shape;
    var kind = s.kind;
    var mat = new THREE.MeshLambertMaterial({ color: colorOf(s.color) });
    var obj = null;
    if (g.type === 'mesh') {
      obj = VV.meshes.build(s, mat);
      if (obj) {
        place(obj, s.pose);
      } else {
        // The browser could not read the file: its fallback, as for a missing file.
        obj = primitive(s.fallback.shape, mat);
        place(obj, s.fallback.pose);
        kind = s.fallback.kind;
      }
    } else {
      obj = primitive(g, mat);
      place(obj, s.pose);
    }
    if (obj.isLineSegments) {
      bones[s.body].add(obj);
    } else {
      (kind === 'collision' ? translucent : solid).add(obj, s.body);
    }
  });
  solid.build(new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors, skinning: true }));
  translucent.build(new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors, skinning: true,
    transparent: true, opacity: 0.6 }));

  // --------------------------------------------------------------- terrain
  // The height grid as one surface. Flat cells of equal height are merged
  // into rectangles (greedy, rows then columns), so flat ground, blocks and
  // stairs cost a few hundred triangles, not tens of thousands; the grid
  // lines every 0.25 m come from a small repeating texture, not line objects.
  function gridTexture() {
    var n = 64;
    var px = new Uint8Array(n * n * 4);
    for (var y = 0; y < n; y++) {
      for (var x = 0; x < n; x++) {
        var line = x < 2 || y < 2;
        var o = 4 * (y * n + x);
        px[o] = px[o + 1] = px[o + 2] = line ? 205 : 255;
        px[o + 3] = 255;
      }
    }
    var tex = new THREE.DataTexture(px, n, n, THREE.RGBAFormat);
    tex.wrapS = tex.wrapT = THREE.RepeatWrapping;
    tex.magFilter = THREE.LinearFilter;
    tex.minFilter = THREE.LinearMipmapLinearFilter;
    tex.generateMipmaps = true;
    tex.needsUpdate = true;
    return tex;
  }

  (function buildTerrain() {
    var tr = data.terrain;
    var nx = tr.nx;
    var ny = tr.ny;
    var H = tr.heights;  // [m], H[j * nx + i] at (x0 + i cell, y0 + j cell)
    var hmin = Infinity;
    var hmax = -Infinity;
    H.forEach(function (h) {
      hmin = Math.min(hmin, h);
      hmax = Math.max(hmax, h);
    });
    var span = Math.max(hmax - hmin, 1e-6);
    var GRID = 0.25;  // grid line spacing [m]
    var pos = [];
    var col = [];
    var uv = [];
    var idx = [];
    function vertex(x, y, h) {
      var a = (h - hmin) / span;
      pos.push(x, y, h);
      col.push(0.62 + 0.25 * a, 0.66 + 0.12 * a, 0.58 - 0.1 * a);
      uv.push(x / GRID, y / GRID);
      return pos.length / 3 - 1;
    }
    var shared = {};  // grid vertex k -> index, for the cells that are not flat
    function gridVertex(i, j) {
      var k = j * nx + i;
      if (shared[k] === undefined) {
        shared[k] = vertex(tr.x0 + i * tr.cell, tr.y0 + j * tr.cell, H[k]);
      }
      return shared[k];
    }
    var cx = nx - 1;
    var cy = ny - 1;
    // Height of cell (i, j) if its four corners are equal, else NaN.
    var flat = new Float64Array(cx * cy);
    for (var j = 0; j < cy; j++) {
      for (var i = 0; i < cx; i++) {
        var h = H[j * nx + i];
        flat[j * cx + i] = (H[j * nx + i + 1] === h && H[(j + 1) * nx + i] === h &&
          H[(j + 1) * nx + i + 1] === h) ? h : NaN;
      }
    }
    var used = new Uint8Array(cx * cy);
    function free(i, j, h) {
      return !used[j * cx + i] && flat[j * cx + i] === h;
    }
    for (j = 0; j < cy; j++) {
      for (i = 0; i < cx; i++) {
        if (used[j * cx + i]) {
          continue;
        }
        h = flat[j * cx + i];
        var v;
        if (isNaN(h)) {
          v = [gridVertex(i, j), gridVertex(i + 1, j), gridVertex(i + 1, j + 1), gridVertex(i, j + 1)];
          used[j * cx + i] = 1;
        } else {
          var w = 1;
          while (i + w < cx && free(i + w, j, h)) {
            w++;
          }
          var d = 1;
          var rowFree = true;
          while (j + d < cy && rowFree) {
            for (var q = i; q < i + w && rowFree; q++) {
              rowFree = free(q, j + d, h);
            }
            if (rowFree) {
              d++;
            }
          }
          for (var jj = j; jj < j + d; jj++) {
            for (var ii = i; ii < i + w; ii++) {
              used[jj * cx + ii] = 1;
            }
          }
          var x0 = tr.x0 + i * tr.cell;
          var y0 = tr.y0 + j * tr.cell;
          var x1 = tr.x0 + (i + w) * tr.cell;
          var y1 = tr.y0 + (j + d) * tr.cell;
          v = [vertex(x0, y0, h), vertex(x1, y0, h), vertex(x1, y1, h), vertex(x0, y1, h)];
        }
        // Counter-clockwise seen from above: the front face is the top.
        idx.push(v[0], v[1], v[2], v[0], v[2], v[3]);
      }
    }
    var geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    geo.setAttribute('color', new THREE.Float32BufferAttribute(col, 3));
    geo.setAttribute('uv', new THREE.Float32BufferAttribute(uv, 2));
    geo.setIndex(idx);
    geo.computeVertexNormals();
    VV.terrainTriangles = idx.length / 3;
    scene.add(tag(new THREE.Mesh(geo, new THREE.MeshLambertMaterial({ vertexColors: THREE.VertexColors,
      map: gridTexture() })), 'terrain'));
  }());

  // ---------------------------------------- CoM path, footholds, CoM marker
  (function buildPaths() {
    var pts = [];
    for (var k = 0; k < nFrames; k++) {
      pts.push(new THREE.Vector3(frames.com[3 * k], frames.com[3 * k + 1], frames.com[3 * k + 2]));
    }
    scene.add(tag(new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
      new THREE.LineBasicMaterial({ color: 0x7b2cbf })), 'com'));
    // All foothold discs in one geometry with per-vertex foot colours: one draw call.
    var disc = new THREE.CircleBufferGeometry(0.03, 20);
    var dpos = disc.getAttribute('position');
    var didx = disc.getIndex().array;
    var nv = dpos.count;
    var pos = new Float32Array(data.footholds.length * nv * 3);
    var col = new Float32Array(data.footholds.length * nv * 3);
    var idx = [];
    data.footholds.forEach(function (f, n) {
      var c = new THREE.Color(VV.FOOT_COLORS[VV.FOOT_NAMES.indexOf(f.foot)]);
      for (var v = 0; v < nv; v++) {
        var o = 3 * (n * nv + v);
        pos[o] = f.p[0] + dpos.getX(v);
        pos[o + 1] = f.p[1] + dpos.getY(v);
        pos[o + 2] = f.p[2] + 0.003;
        col[o] = c.r;
        col[o + 1] = c.g;
        col[o + 2] = c.b;
      }
      for (var q = 0; q < didx.length; q++) {
        idx.push(n * nv + didx[q]);
      }
    });
    if (data.footholds.length) {
      var geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.BufferAttribute(pos, 3));
      geo.setAttribute('color', new THREE.BufferAttribute(col, 3));
      geo.setIndex(idx);
      scene.add(tag(new THREE.Mesh(geo, new THREE.MeshBasicMaterial({ vertexColors: THREE.VertexColors,
        transparent: true, opacity: 0.8 })), 'footholds'));
    }
  }());
  var comMarker = tag(new THREE.Mesh(new THREE.SphereBufferGeometry(0.025, 12, 8),
    new THREE.MeshBasicMaterial({ color: 0x7b2cbf })), 'com');
  scene.add(comMarker);

  // ------------------------------------------------------- force arrows
  var fmax = 1;
  for (var q = 0; q < frames.forces.length; q += 3) {
    fmax = Math.max(fmax, Math.hypot(frames.forces[q], frames.forces[q + 1], frames.forces[q + 2]));
  }
  // Arrow scale: the largest force is 0.4-1 m long, at a round number of N per 0.1 m.
  var nPerDm = Math.pow(10, Math.floor(Math.log10(fmax / 8)));
  [1, 2, 5, 10].some(function (m) {
    if (nPerDm * m >= fmax / 8) {
      nPerDm *= m;
      return true;
    }
    return false;
  });
  var forceScale = 0.1 / nPerDm;  // [m/N]
  var UP = new THREE.Vector3(0, 1, 0);
  var shaftGeo = new THREE.CylinderBufferGeometry(0.009, 0.009, 1, 10);
  shaftGeo.translate(0, 0.5, 0);
  var headGeo = new THREE.ConeBufferGeometry(0.025, 1, 14);
  headGeo.translate(0, 0.5, 0);
  // The four arrows are one skinned mesh (one draw call): per foot a root
  // bone at the foot, pointing +y along the force, with a shaft bone and a
  // head bone that scale to the length; a hidden arrow is scaled to zero.
  // Drawn over everything: a force on the robot points up the leg that would hide it.
  var arrows = (function buildArrows() {
    var arrowBones = [];
    var part = { pos: [], col: [], bone: [] };
    function addGeometry(geo, boneIndex, color) {
      var g = geo.index ? geo.toNonIndexed() : geo;
      var p = g.getAttribute('position');
      for (var i = 0; i < p.count; i++) {
        part.pos.push(p.getX(i), p.getY(i), p.getZ(i));
        part.col.push(color.r, color.g, color.b);
        part.bone.push(boneIndex, 0, 0, 0);
      }
    }
    var list = VV.FOOT_COLORS.map(function (hex, f) {
      var root = tag(new THREE.Bone(), 'arrows');
      var shaft = new THREE.Bone();
      var head = new THREE.Bone();
      root.add(shaft, head);
      scene.add(root);
      arrowBones.push(shaft, head);
      var color = new THREE.Color(hex);
      addGeometry(shaftGeo, 2 * f, color);
      addGeometry(headGeo, 2 * f + 1, color);
      return {
        position: root.position,
        quaternion: root.quaternion,
        visible: false,
        // Shaft then head along +y, [m] in all.
        setLength: function (len) {
          var hl = Math.min(0.06, 0.35 * len);
          shaft.scale.set(1, len - hl, 1);
          head.scale.set(1, hl, 1);
          head.position.y = len - hl;
        },
        hide: function () {
          shaft.scale.set(0, 0, 0);
          head.scale.set(0, 0, 0);
        }
      };
    });
    var geo = new THREE.BufferGeometry();
    var nv = part.pos.length / 3;
    geo.setAttribute('position', new THREE.Float32BufferAttribute(part.pos, 3));
    geo.setAttribute('color', new THREE.Float32BufferAttribute(part.col, 3));
    geo.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(part.bone, 4));
    var w = new Float32Array(4 * nv);
    for (var i = 0; i < nv; i++) {
      w[4 * i] = 1;
    }
    geo.setAttribute('skinWeight', new THREE.BufferAttribute(w, 4));
    var mesh = tag(new THREE.SkinnedMesh(geo, new THREE.MeshBasicMaterial({ vertexColors: THREE.VertexColors,
      skinning: true, depthTest: false, transparent: true, opacity: 0.9 })), 'arrows');
    mesh.bind(new THREE.Skeleton(arrowBones), new THREE.Matrix4());
    mesh.frustumCulled = false;
    mesh.renderOrder = 10;
    scene.add(mesh);
    list.forEach(function (a) {
      a.hide();
    });
    return list;
  }());

  // ------------------------------------------------------- posing at time t
  var tmpA = new THREE.Quaternion();
  var tmpB = new THREE.Quaternion();
  var tmpV = new THREE.Vector3();
  var basePos = new THREE.Vector3();
  var lastBase = null;

  function lerpArray(arr, stride, i0, a, off, out) {
    var b = i0 * stride + off;
    var c = Math.min(i0 + 1, nFrames - 1) * stride + off;
    out.set(arr[b] + a * (arr[c] - arr[b]), arr[b + 1] + a * (arr[c + 1] - arr[b + 1]),
      arr[b + 2] + a * (arr[c + 2] - arr[b + 2]));
    return out;
  }

  // Camera: from the front-left side, looking at the base at t = 0.
  var p0 = frames.poses[0];
  camera.position.set(p0[0] + 0.9, p0[1] - 2.0, p0[2] + 0.6);
  var controls = new THREE.OrbitControls(camera, canvas);
  controls.target.set(p0[0], p0[1], p0[2] - 0.15);
  controls.enableDamping = false;
  controls.update();
  controls.addEventListener('change', function () {
    state.dirty = true;
  });

  function pose(t) {
    var u = Math.max(0, Math.min(1, t / T)) * (nFrames - 1);
    var i0 = Math.min(Math.floor(u), nFrames - 2);
    var a = u - i0;
    for (var b = 0; b < bones.length; b++) {
      var g = bones[b];
      var p = frames.poses[b];
      lerpArray(p, 7, i0, a, 0, g.position);
      var o0 = i0 * 7 + 3;
      var o1 = (i0 + 1) * 7 + 3;
      tmpA.set(p[o0], p[o0 + 1], p[o0 + 2], p[o0 + 3]);
      tmpB.set(p[o1], p[o1 + 1], p[o1 + 2], p[o1 + 3]);
      THREE.Quaternion.slerp(tmpA, tmpB, g.quaternion, a);
    }
    lerpArray(frames.com, 3, i0, a, 0, comMarker.position);
    var near = a < 0.5 ? i0 : i0 + 1;
    for (var f = 0; f < 4; f++) {
      var inContact = frames.contact[near * 4 + f] === 1;
      lerpArray(frames.forces, 12, i0, a, 3 * f, tmpV);
      var len = tmpV.length();
      arrows[f].visible = inContact && len > 1e-6;
      if (arrows[f].visible) {
        // Arrow starts at the foot and shows the force on the robot.
        lerpArray(frames.feet, 12, i0, a, 3 * f, arrows[f].position);
        arrows[f].quaternion.setFromUnitVectors(UP, tmpV.divideScalar(len));
        arrows[f].setLength(Math.max(len * forceScale, 0.03));
      } else {
        arrows[f].hide();
      }
    }
    lerpArray(frames.poses[0], 7, i0, a, 0, basePos);
    if (state.follow && lastBase) {
      tmpV.subVectors(basePos, lastBase);
      camera.position.add(tmpV);
      controls.target.add(tmpV);
    }
    lastBase = lastBase || new THREE.Vector3();
    lastBase.copy(basePos);
  }

  // The canvas size is read only when it changed (ResizeObserver), not every
  // frame: a read after a DOM change would force a layout in the frame.
  var sizeKnown = false;
  if (window.ResizeObserver) {
    new window.ResizeObserver(function () {
      sizeKnown = false;
      state.dirty = true;
    }).observe(canvas);
  }
  var lastRatio = null;
  function resize() {
    if (sizeKnown && lastRatio === renderer.getPixelRatio()) {
      return;
    }
    var w = canvas.clientWidth;
    var h = canvas.clientHeight;
    lastRatio = renderer.getPixelRatio();
    sizeKnown = !!window.ResizeObserver;
    if (canvas.width !== Math.floor(w * lastRatio) || canvas.height !== Math.floor(h * lastRatio)) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(h, 1);
      camera.updateProjectionMatrix();
      state.dirty = true;
    }
  }

  VV.scene3d = {
    scene: scene,
    renderer: renderer,
    camera: camera,
    arrows: arrows,
    nPerDm: nPerDm,  // force-arrow scale: N per 0.1 m
    baseRatio: baseRatio,
    // Poses everything at t [s] and draws the view.
    render: function (t) {
      resize();
      pose(t);
      renderer.render(scene, camera);
    },
    // Draw calls of the last render (three.js count).
    drawCalls: function () {
      return renderer.info.render.calls;
    }
  };
  VV.phases.scene = performance.now();
}(window.VV));
