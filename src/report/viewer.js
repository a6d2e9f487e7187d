// The WebGL viewer of one complex mode shape (corrugation's HTML report; no external code).
// u(t) = s (φ_re cos ωt − φ_im sin ωt) on the undeformed mesh; s from the slider, as a
// fraction of the mesh's extent per unit of the largest nodal amplitude.
window.corrugationViewer = (function () {
  var COLOURS = {
    'high wheel': [0.75, 0.22, 0.17], 'low wheel': [0.14, 0.44, 0.64], 'axle': [0.45, 0.45, 0.45],
    'high rail': [0.15, 0.15, 0.15], 'low rail': [0.15, 0.15, 0.15], 'sleepers': [0.55, 0.4, 0.25]
  };
  var VERTEX = 'attribute vec3 p; attribute vec3 re; attribute vec3 im; attribute vec3 colour;' +
    'uniform mat4 mvp; uniform float s; uniform float c; uniform float sn; varying vec3 v;' +
    'void main() { gl_Position = mvp * vec4(p + s * (re * c - im * sn), 1.0); v = colour; }';
  var FRAGMENT = 'precision mediump float; varying vec3 v; void main() { gl_FragColor = vec4(v, 1.0); }';

  function compile(gl, type, source) {
    var shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
      throw new Error('shader: ' + gl.getShaderInfoLog(shader));
    }
    return shader;
  }

  function colourOf(shape, node) {
    var name = shape.component_names[shape.components[node]] || '';
    return COLOURS[name] || [0.5, 0.5, 0.3];
  }

  // Non-indexed vertex arrays of `indices` (triangles when shaded, else lines).
  function expand(shape, indices, shaded) {
    var n = indices.length;
    var out = { p: new Float32Array(3 * n), re: new Float32Array(3 * n), im: new Float32Array(3 * n),
      colour: new Float32Array(3 * n), count: n };
    var P = shape.positions_m, R = shape.real, I = shape.imaginary;
    var light = [0.3, -0.5, 0.81];
    for (var k = 0; k < n; k++) {
      var node = indices[k], shade = 1.0;
      if (shaded) {
        var t = k - (k % 3), a = indices[t], b = indices[t + 1], c = indices[t + 2];
        var u = [P[3*b] - P[3*a], P[3*b+1] - P[3*a+1], P[3*b+2] - P[3*a+2]];
        var w = [P[3*c] - P[3*a], P[3*c+1] - P[3*a+1], P[3*c+2] - P[3*a+2]];
        var nx = u[1]*w[2] - u[2]*w[1], ny = u[2]*w[0] - u[0]*w[2], nz = u[0]*w[1] - u[1]*w[0];
        var len = Math.sqrt(nx*nx + ny*ny + nz*nz) || 1;
        shade = 0.45 + 0.55 * Math.abs((nx*light[0] + ny*light[1] + nz*light[2]) / len);
      } else {
        shade = 0.8;
      }
      var col = colourOf(shape, node);
      for (var j = 0; j < 3; j++) {
        out.p[3*k+j] = P[3*node+j];
        out.re[3*k+j] = R[3*node+j];
        out.im[3*k+j] = I[3*node+j];
        out.colour[3*k+j] = col[j] * shade;
      }
    }
    return out;
  }

  function buffers(gl, arrays) {
    var b = { count: arrays.count };
    ['p', 're', 'im', 'colour'].forEach(function (name) {
      b[name] = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, b[name]);
      gl.bufferData(gl.ARRAY_BUFFER, arrays[name], gl.STATIC_DRAW);
    });
    return b;
  }

  function multiply(a, b) {
    var out = new Float32Array(16);
    for (var i = 0; i < 4; i++) {
      for (var j = 0; j < 4; j++) {
        var sum = 0;
        for (var k = 0; k < 4; k++) { sum += a[k*4 + j] * b[i*4 + k]; }
        out[i*4 + j] = sum;
      }
    }
    return out;
  }

  function perspective(fovy, aspect, near, far) {
    var f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
    return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1,
      0, 0, 2 * far * near * nf, 0]);
  }

  function lookAt(eye, up) {
    var z = [eye[0], eye[1], eye[2]], l = Math.hypot(z[0], z[1], z[2]);
    z = [z[0]/l, z[1]/l, z[2]/l];
    var x = [up[1]*z[2] - up[2]*z[1], up[2]*z[0] - up[0]*z[2], up[0]*z[1] - up[1]*z[0]];
    l = Math.hypot(x[0], x[1], x[2]) || 1;
    x = [x[0]/l, x[1]/l, x[2]/l];
    var y = [z[1]*x[2] - z[2]*x[1], z[2]*x[0] - z[0]*x[2], z[0]*x[1] - z[1]*x[0]];
    var d = function (a) { return -(a[0]*eye[0] + a[1]*eye[1] + a[2]*eye[2]); };
    return new Float32Array([x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0,
      d(x), d(y), d(z), 1]);
  }

  function start(shape) {
    var canvas = document.getElementById('viewer');
    var status = document.getElementById('viewer-status');
    if (!canvas) { return 'no canvas'; }
    var gl = canvas.getContext('webgl', { preserveDrawingBuffer: true, antialias: true });
    if (!gl) {
      if (status) { status.textContent = 'WebGL is not available in this browser: no 3-D view.'; }
      return 'unavailable';
    }
    var program = gl.createProgram();
    gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, VERTEX));
    gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, FRAGMENT));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      throw new Error('program: ' + gl.getProgramInfoLog(program));
    }
    var attributes = {};
    ['p', 're', 'im', 'colour'].forEach(function (n) { attributes[n] = gl.getAttribLocation(program, n); });
    var uniforms = {};
    ['mvp', 's', 'c', 'sn'].forEach(function (n) { uniforms[n] = gl.getUniformLocation(program, n); });
    var triangles = buffers(gl, expand(shape, shape.triangles, true));
    var lines = buffers(gl, expand(shape, shape.lines, false));
    var amplitude = 0;
    for (var i = 0; i < shape.real.length; i += 3) {
      var a2 = 0;
      for (var j = 0; j < 3; j++) { a2 += shape.real[i+j] * shape.real[i+j] + shape.imaginary[i+j] * shape.imaginary[i+j]; }
      amplitude = Math.max(amplitude, Math.sqrt(a2));
    }
    var extent = shape.extent_m || 1;
    var view = { yaw: -0.9, pitch: 0.45, distance: 1.6 * extent, phase: 0, paused: false };
    var slider = document.getElementById('scale');
    var scaleText = document.getElementById('scale-value');
    function scale() {
      var fraction = slider ? Number(slider.value) / 100 * 0.08 : 0.024;
      if (scaleText) {
        scaleText.textContent = 'largest displacement drawn: ' + (fraction * extent * 1000).toFixed(0) + ' mm';
      }
      return amplitude > 0 ? fraction * extent / amplitude : 0;
    }
    function draw() {
      var w = canvas.width, h = canvas.height;
      gl.viewport(0, 0, w, h);
      gl.clearColor(0.957, 0.965, 0.973, 1);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      gl.enable(gl.DEPTH_TEST);
      gl.useProgram(program);
      var cp = Math.cos(view.pitch);
      var eye = [view.distance * cp * Math.cos(view.yaw), view.distance * cp * Math.sin(view.yaw),
        view.distance * Math.sin(view.pitch)];
      var mvp = multiply(perspective(0.7, w / h, extent * 0.01, extent * 20), lookAt(eye, [0, 0, 1]));
      gl.uniformMatrix4fv(uniforms.mvp, false, mvp);
      gl.uniform1f(uniforms.s, scale());
      gl.uniform1f(uniforms.c, Math.cos(view.phase));
      gl.uniform1f(uniforms.sn, Math.sin(view.phase));
      [[triangles, gl.TRIANGLES], [lines, gl.LINES]].forEach(function (pair) {
        var b = pair[0];
        if (!b.count) { return; }
        ['p', 're', 'im', 'colour'].forEach(function (n) {
          if (attributes[n] < 0) { return; }
          gl.bindBuffer(gl.ARRAY_BUFFER, b[n]);
          gl.enableVertexAttribArray(attributes[n]);
          gl.vertexAttribPointer(attributes[n], 3, gl.FLOAT, false, 0, 0);
        });
        gl.drawArrays(pair[1], 0, b.count);
      });
    }
    var last = null;
    function frame(time) {
      if (last !== null && !view.paused) { view.phase += (time - last) / 1500 * 2 * Math.PI; }
      last = time;
      draw();
      window.requestAnimationFrame(frame);
    }
    var drag = null;
    canvas.addEventListener('mousedown', function (e) { drag = [e.clientX, e.clientY]; });
    window.addEventListener('mouseup', function () { drag = null; });
    window.addEventListener('mousemove', function (e) {
      if (!drag) { return; }
      view.yaw -= (e.clientX - drag[0]) * 0.01;
      view.pitch = Math.max(-1.5, Math.min(1.5, view.pitch + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY];
    });
    function zoom(factor) { view.distance = Math.max(0.05 * extent, Math.min(10 * extent, view.distance * factor)); }
    canvas.addEventListener('wheel', function (e) { e.preventDefault(); zoom(e.deltaY > 0 ? 1.1 : 1 / 1.1); }, { passive: false });
    var bind = function (id, f) { var b = document.getElementById(id); if (b) { b.addEventListener('click', f); } };
    bind('zoom-in', function () { zoom(1 / 1.25); });
    bind('zoom-out', function () { zoom(1.25); });
    bind('pause', function (e) { view.paused = !view.paused; e.target.textContent = view.paused ? 'play' : 'pause'; });
    view.phase = 0.5;
    draw();
    var error = gl.getError();
    if (error !== gl.NO_ERROR) { throw new Error('WebGL error ' + error); }
    if (status) {
      status.textContent = (triangles.count / 3) + ' triangles, ' + (lines.count / 2) + ' lines; colours: wheels red (high) and blue (low), axle grey, rails black, sleepers brown.';
    }
    window.requestAnimationFrame(frame);
    return 'ok';
  }

  return { start: start };
})();
