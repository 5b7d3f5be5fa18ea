// hopper animation player: drives every element of class hopper-player on the page.
// Data (JSON in script.hp-data): t (s), stance, foot/knee/hip/com (m, world, y up),
// arrow (m, the scaled and clipped contact-force arrow), force (N), weight (N),
// panels (px geometry of the figure's plotting areas, for the time cursor).
// URL parameter ?t=<seconds> shows that time (paused), as if the slider had been moved.
// While playing, the root element carries data-time (the playback clock, s) and data-frames
// (the animation frames drawn since the page loaded) beside data-knot.
(function () {
  'use strict';
  var SVG_NS = 'http://www.w3.org/2000/svg';

  function setAttrs(el, attrs) {
    Object.keys(attrs).forEach(function (key) { el.setAttribute(key, attrs[key]); });
  }

  function fmt(v, digits) { return Number(v).toFixed(digits); }

  // Like fmt, without a minus sign on values that round to zero.
  function fmtSigned(v, digits) { return fmt(Number(fmt(v, digits)) + 0, digits); }

  function player(root) {
    var data = JSON.parse(root.querySelector('script.hp-data').textContent);
    var pick = function (sel) { return root.querySelector(sel); };
    var slider = pick('.hp-slider');
    var play = pick('.hp-play');
    var speed = pick('.hp-speed');
    var readout = pick('.hp-readout');
    var link1 = pick('.hp-link1');
    var link2 = pick('.hp-link2');
    var knee = pick('.hp-knee');
    var hip = pick('.hp-hip');
    var foot = pick('.hp-foot');
    var com = pick('.hp-com');
    var trace = pick('.hp-trace');
    var force = pick('.hp-force');
    var n = data.t.length;
    var last = n - 1;

    var cursors = [];
    var figure = pick('.hp-figure svg');
    if (figure) {
      data.panels.forEach(function (g) {
        var line = document.createElementNS(SVG_NS, 'line');
        setAttrs(line, { y1: g.top, y2: g.bottom, 'class': 'hp-cursor' });
        figure.appendChild(line);
        cursors.push({ el: line, g: g });
      });
    }

    var knot = 0;
    var playing = false;
    var simTime = 0;
    var lastStamp = null;
    var frames = 0;

    function show(k) {
      knot = Math.max(0, Math.min(last, Math.round(k)));
      var f = data.foot[knot], kn = data.knee[knot], h = data.hip[knot], c = data.com[knot];
      setAttrs(link1, { x1: f[0], y1: f[1], x2: kn[0], y2: kn[1] });
      setAttrs(link2, { x1: kn[0], y1: kn[1], x2: h[0], y2: h[1] });
      setAttrs(knee, { cx: kn[0], cy: kn[1] });
      setAttrs(hip, { cx: h[0], cy: h[1] });
      setAttrs(foot, { cx: f[0], cy: f[1] });
      setAttrs(com, { cx: c[0], cy: c[1] });
      foot.setAttribute('class', data.stance[knot] ? 'hp-foot hp-stance' : 'hp-foot');
      trace.setAttribute('points', data.com.slice(0, knot + 1).map(function (p) {
        return p[0] + ',' + p[1];
      }).join(' '));
      var a = data.arrow[knot];
      var len = Math.sqrt(a[0] * a[0] + a[1] * a[1]);
      setAttrs(force, { x1: f[0], y1: f[1], x2: f[0] + a[0], y2: f[1] + a[1] });
      force.style.display = len > 1e-3 ? '' : 'none';
      var fx = data.force[knot][0], fy = data.force[knot][1];
      var mag = Math.sqrt(fx * fx + fy * fy);
      var weights = data.weight > 0 ? mag / data.weight : 0;
      readout.textContent = 't = ' + fmt(data.t[knot], 2) + ' s \u00b7 ' +
        (data.stance[knot] ? 'stance' : 'flight') + ' \u00b7 foot y = ' + fmtSigned(f[1], 3) +
        ' m \u00b7 |\u03bb| = ' + fmt(mag, 1) +
        ' N = ' + fmt(weights, 2) + ' mg' + (data.clipped[knot] ? ' (arrow clipped)' : '');
      var t = data.t[knot];
      cursors.forEach(function (cur) {
        var g = cur.g;
        var x = g.left + (t - g.t0) / (g.t1 - g.t0 || 1) * (g.right - g.left);
        setAttrs(cur.el, { x1: x, x2: x });
      });
      slider.value = String(knot);
      root.setAttribute('data-knot', String(knot));
    }

    function step(stamp) {
      if (!playing) { return; }
      if (lastStamp !== null) {
        simTime += (stamp - lastStamp) / 1000 * parseFloat(speed.value);
        if (simTime > data.t[last]) { simTime = 0; }
      }
      lastStamp = stamp;
      frames += 1;
      root.setAttribute('data-frames', String(frames));
      root.setAttribute('data-time', String(simTime));
      show(simTime / data.h);
      window.requestAnimationFrame(step);
    }

    function start() {
      if (knot >= last) { simTime = 0; } else { simTime = data.t[knot]; }
      playing = true;
      lastStamp = null;
      play.textContent = 'Pause';
      window.requestAnimationFrame(step);
    }

    function pause() {
      playing = false;
      play.textContent = 'Play';
    }

    slider.addEventListener('input', function () {
      pause();
      show(parseInt(slider.value, 10));
    });
    play.addEventListener('click', function () { if (playing) { pause(); } else { start(); } });

    var query = new URLSearchParams(window.location.search);
    var tParam = parseFloat(query.get('t'));
    if (Number.isFinite(tParam)) {
      slider.value = String(Math.round(tParam / data.h));
      slider.dispatchEvent(new Event('input'));
    } else {
      show(0);
      if (data.autoplay) { start(); }
    }
    root.setAttribute('data-ready', '1');
  }

  Array.prototype.forEach.call(document.querySelectorAll('.hopper-player'), player);
})();
