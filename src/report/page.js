// The page's self-check and hover (corrugation's HTML report; no external code).
// Uncaught errors and console.error calls are counted into <html data-errors>; start() marks
// <html data-ready="1"> once everything has run, so a headless browser's --dump-dom shows
// whether the page ran cleanly.
var corrugationPage = (function () {
  var root = document.documentElement;
  var errors = 0;
  var messages = [];
  function count(message) {
    errors += 1;
    messages.push(String(message));
    root.setAttribute('data-errors', String(errors));
    root.setAttribute('data-error-messages', messages.join(' | '));
  }
  window.addEventListener('error', function (e) { count(e.message || 'error'); });
  window.addEventListener('unhandledrejection', function (e) { count(e.reason || 'rejection'); });
  var consoleError = console.error;
  console.error = function () {
    count(Array.prototype.join.call(arguments, ' '));
    return consoleError.apply(console, arguments);
  };

  function data() {
    var element = document.getElementById('report-data');
    return element ? JSON.parse(element.textContent) : {};
  }

  function percent(x) { return (100 * x).toFixed(x < 0.1 ? 2 : 1) + ' %'; }

  // Hover on the ξ–f scatter: the i-th <circle> of the plot is data.points[i].
  function scatterHover(points) {
    var plot = document.getElementById('scatter');
    var tip = document.getElementById('tooltip');
    if (!plot || !tip) { return 0; }
    var circles = plot.querySelectorAll('circle');
    if (circles.length !== points.length) {
      count('scatter: ' + circles.length + ' dots for ' + points.length + ' modes');
      return circles.length;
    }
    Array.prototype.forEach.call(circles, function (circle, i) {
      var p = points[i];
      circle.setAttribute('data-mode', String(i));
      circle.style.cursor = 'pointer';
      circle.addEventListener('mouseenter', function (e) {
        var lines = ['f = ' + p.frequency_hz.toFixed(2) + ' Hz',
          'ξ = ' + p.damping_ratio.toPrecision(4) + (p.unstable ? '  (unstable)' : ''),
          'v/f = ' + p.wavelength_mm.toFixed(1) + ' mm'];
        Object.keys(p.shares).forEach(function (name) {
          lines.push(name + ': ' + percent(p.shares[name]));
        });
        tip.textContent = lines.join('\n');
        tip.hidden = false;
        tip.style.left = (e.pageX + 12) + 'px';
        tip.style.top = (e.pageY + 12) + 'px';
        circle.setAttribute('stroke', 'black');
      });
      circle.addEventListener('mouseleave', function () {
        tip.hidden = true;
        circle.removeAttribute('stroke');
      });
    });
    return circles.length;
  }

  // '#only=ID' shows the element ID alone at the top left (screenshots of one part).
  function only() {
    var match = /only=([\w-]+)/.exec(window.location.hash);
    if (!match) { return; }
    var target = document.getElementById(match[1]);
    if (!target) { count('no element ' + match[1]); return; }
    root.classList.add('only-one');
    for (var e = target; e && e.tagName !== 'MAIN'; e = e.parentElement) {
      e.classList.add('shown');
    }
    window.scrollTo(0, 0);
  }

  // '#hover-test': hovers the least-damped mode's dot and copies the tooltip into
  // <html data-hover> (the browser test reads it with --dump-dom).
  function hoverTest(points) {
    if (!/hover-test/.test(window.location.hash) || !points.length) { return; }
    var least = 0;
    points.forEach(function (p, i) { if (p.damping_ratio < points[least].damping_ratio) { least = i; } });
    var circle = document.querySelector('#scatter circle[data-mode="' + least + '"]');
    if (!circle) { count('hover test: no dot ' + least); return; }
    circle.dispatchEvent(new MouseEvent('mouseenter', { clientX: 10, clientY: 10 }));
    var tip = document.getElementById('tooltip');
    root.setAttribute('data-hover', tip.hidden ? '' : tip.textContent.replace(/\n/g, '; '));
  }

  function start() {
    try {
      var d = data();
      root.setAttribute('data-kind', d.kind || '');
      root.setAttribute('data-dots', String(scatterHover(d.points || [])));
      hoverTest(d.points || []);
      if (d.shape && window.corrugationViewer) {
        root.setAttribute('data-webgl', window.corrugationViewer.start(d.shape));
      } else {
        root.setAttribute('data-webgl', 'no shape');
      }
      only();
    } catch (e) {
      count(e && e.stack ? e.stack : e);
    }
    root.setAttribute('data-ready', '1');
  }

  return { start: start, count: count };
})();
