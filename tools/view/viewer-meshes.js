/* vertebra-view, module 2 of 6 (meshes): URDF mesh files inlined by
 * vertebra-view (data.meshes: STL as base64, OBJ and COLLADA as text), parsed
 * with the three.js loaders of Debian's libjs-three (STLLoader, OBJLoader,
 * ColladaLoader, inlined only when a mesh of that format is present).
 * Adds VV.meshes.build(shape, material) -> THREE.Object3D, or null when the
 * file cannot be read (the caller draws the shape's fallback and the legend
 * says so).
 *
 * Frames and units: mesh coordinates are the URDF visual frame's, scaled by
 * the URDF <mesh scale>. A COLLADA file's <unit> is applied, its <up_axis> is
 * not: its coordinates are used as written, as for STL and OBJ (the URDF
 * visual origin already places them in the link).
 */
/* global THREE */
(function (VV) {
  'use strict';

  var files = VV.data.meshes || [];
  var parsed = [];       // per file: { object, triangles } or { error }
  var stats = { built: 0, triangles: 0, failed: [] };
  var WHITE_PIXEL = 'data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8/' +
    '5+hHgAHggJ/PchI7wAAAABJRU5ErkJggg==';

  function base64ToArrayBuffer(text) {
    var bin = window.atob(text);
    var out = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) {
      out[i] = bin.charCodeAt(i);
    }
    return out.buffer;
  }

  function triangleCount(geo) {
    if (geo.index) {
      return geo.index.count / 3;
    }
    var p = geo.getAttribute('position');
    return p ? p.count / 3 : 0;
  }

  // Every mesh under obj, with its triangle count summed.
  function countTriangles(obj) {
    var n = 0;
    obj.traverse(function (o) {
      if (o.isMesh && o.geometry && o.geometry.isBufferGeometry) {
        n += triangleCount(o.geometry);
      }
    });
    return n;
  }

  function parseFile(f) {
    if (f.format === 'stl') {
      var geo = new THREE.STLLoader().parse(base64ToArrayBuffer(f.base64));
      if (!geo.getAttribute('normal')) {
        geo.computeVertexNormals();
      }
      return new THREE.Mesh(geo);
    }
    if (f.format === 'obj') {
      return new THREE.OBJLoader().parse(f.text);
    }
    if (f.format === 'dae') {
      // Textures are not inlined: every image the file names loads as one white pixel.
      var manager = new THREE.LoadingManager();
      manager.setURLModifier(function () {
        return WHITE_PIXEL;
      });
      var dae = new THREE.ColladaLoader(manager).parse(f.text, '');
      dae.scene.quaternion.set(0, 0, 0, 1);  // keep the file's axes (see above)
      return dae.scene;
    }
    throw new Error('format ' + f.format + ' not supported');
  }

  function fileAt(i) {
    if (parsed[i] === undefined) {
      try {
        var obj = parseFile(files[i]);
        var tris = countTriangles(obj);
        parsed[i] = tris > 0 ? { object: obj, triangles: tris }
          : { error: 'no triangles' };
      } catch (e) {
        parsed[i] = { error: String(e && e.message ? e.message : e) };
      }
    }
    return parsed[i];
  }

  // A copy of file i's object, drawn in `material` (the URDF colour), or with
  // the file's own colours (Lambert) when the URDF gives none.
  function build(shape, material) {
    var g = shape.shape;
    var entry = fileAt(g.mesh);
    if (entry.error) {
      stats.failed.push(shape.link + ' (' + files[g.mesh].name + ': ' + entry.error + ')');
      return null;
    }
    var obj = entry.object.clone();
    obj.traverse(function (o) {
      if (!o.isMesh) {
        return;
      }
      if (shape.hasColor || !o.material) {
        o.material = material;
      } else {
        var own = Array.isArray(o.material) ? o.material[0] : o.material;
        o.material = new THREE.MeshLambertMaterial({ color: own.color ? own.color.clone() : 0xb3b3b3 });
      }
    });
    var holder = new THREE.Group();
    obj.scale.multiply(new THREE.Vector3(g.scale[0], g.scale[1], g.scale[2]));
    holder.add(obj);
    stats.built++;
    stats.triangles += entry.triangles;
    return holder;
  }

  VV.meshes = { build: build, stats: stats, files: files.length };
}(window.VV));
