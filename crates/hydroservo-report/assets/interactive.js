/* hydroservo's interactive charts: each <details class="chart"> box draws
   its chart with uPlot when first opened. Its data is inlined JSON (a page
   that travels alone) or a script beside the page (data-src) that sets
   window.HYDROSERVO_CHARTS[id]. Panes share the x range: zooming one
   (drag) zooms all; the buttons pan and zoom out; double-click resets. */
(function () {
  "use strict";
  var store = (window.HYDROSERVO_CHARTS = window.HYDROSERVO_CHARTS || {});

  function withData(box, id, done) {
    if (store[id]) return done(store[id]);
    var inline = box.querySelector('script[type="application/json"]');
    if (inline) {
      store[id] = JSON.parse(inline.textContent);
      return done(store[id]);
    }
    var s = document.createElement("script");
    s.src = box.getAttribute("data-src");
    s.onload = function () {
      if (store[id]) done(store[id]);
      else console.error("hydroservo chart " + id + ": " + s.src + " holds no data");
    };
    s.onerror = function () {
      console.error("hydroservo chart " + id + ": cannot read " + s.src);
    };
    document.head.appendChild(s);
  }

  function readout(digits) {
    return function (u, v) {
      return v == null ? "\u2013" : Number(v).toPrecision(digits);
    };
  }

  function build(box, d) {
    var target = box.querySelector(".chart-box");
    var width = Math.max(240, target.clientWidth);
    var height = width < 500 ? 170 : 210;
    var plots = [];
    var syncing = false;
    var xmin = d.x[0], xmax = d.x[d.x.length - 1];
    function setX(min, max) {
      syncing = true;
      plots.forEach(function (p) { p.setScale("x", { min: min, max: max }); });
      syncing = false;
    }
    d.panes.forEach(function (pane, k) {
      var series = [{ label: d.x_label, value: readout(6) }];
      pane.series.forEach(function (s) {
        series.push({ label: s.label, stroke: s.color, width: 1.25, dash: s.dashed ? [6, 4] : undefined,
                      value: readout(5), spanGaps: false });
      });
      var opts = {
        width: width, height: height, title: pane.title,
        scales: { x: { time: false, distr: d.log_x ? 3 : 1 } },
        cursor: { sync: { key: box.getAttribute("data-chart") }, drag: { x: true, y: false } },
        axes: [{ label: k === d.panes.length - 1 ? d.x_label : "" }, { label: pane.y_label, size: 64 }],
        series: series,
        hooks: {
          setScale: [function (u, key) {
            if (key !== "x" || syncing) return;
            var min = u.scales.x.min, max = u.scales.x.max;
            syncing = true;
            plots.forEach(function (p) { if (p !== u) p.setScale("x", { min: min, max: max }); });
            syncing = false;
          }],
        },
      };
      var data = [d.x];
      pane.series.forEach(function (s) { data.push(s.y); });
      plots.push(new uPlot(opts, data, target));
    });
    var bar = document.createElement("div");
    bar.className = "chart-buttons";
    [["\u2190 pan", -0.5, 1], ["pan \u2192", 0.5, 1], ["zoom out", 0, 2], ["reset", null, null]].forEach(function (b) {
      var button = document.createElement("button");
      button.type = "button";
      button.textContent = b[0];
      button.addEventListener("click", function () {
        if (b[1] === null) return setX(xmin, xmax);
        var x = plots[0].scales.x, span = x.max - x.min, mid = (x.min + x.max) / 2 + b[1] * span;
        var half = Math.min((span * b[2]) / 2, (xmax - xmin) / 2);
        mid = Math.min(Math.max(mid, xmin + half), xmax - half);
        setX(mid - half, mid + half);
      });
      bar.appendChild(button);
    });
    box.insertBefore(bar, target);
    window.addEventListener("resize", function () {
      var w = Math.max(240, target.clientWidth);
      plots.forEach(function (p) { p.setSize({ width: w, height: height }); });
    });
    box.hydroservoPlots = plots;
  }

  function open(box) {
    if (box.hydroservoPlots || box.hydroservoOpening) return;
    box.hydroservoOpening = true;
    withData(box, box.getAttribute("data-chart"), function (d) { build(box, d); });
  }

  function init() {
    Array.prototype.forEach.call(document.querySelectorAll("details.chart"), function (box) {
      box.addEventListener("toggle", function () { if (box.open) open(box); });
      if (box.open) open(box);
    });
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", init);
  else init();
})();
