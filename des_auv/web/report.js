// des-auv report: search, state details, the witness stepper, the run slider.
// Everything it shows is already in the page; it makes no request.
(function () {
  "use strict";
  var data = JSON.parse(document.getElementById("report-data").textContent);
  var models = {};
  data.models.forEach(function (m) { models[m.id] = m; });
  var witnesses = {};
  data.witnesses.forEach(function (w) { witnesses[w.id] = w; });

  function text(el, s) { el.textContent = s; return el; }
  function make(tag, s) { return text(document.createElement(tag), s || ""); }
  function node(model, q) { return document.getElementById(model + "s" + q); }

  // ------------------------------------------------------------- a state's details
  function showState(model, q) {
    var m = models[model], st = m.states[q];
    var article = document.getElementById(model);
    var info = article.querySelector(".info");
    article.querySelectorAll("g.node.selected").forEach(function (g) {
      g.classList.remove("selected");
    });
    var g = node(model, q);
    if (g) { g.classList.add("selected"); }
    info.textContent = "";
    var head = make("strong", st.name + (st.label && st.label !== st.name ? " — " + st.label : ""));
    info.appendChild(head);
    var why = document.createElement("ul");
    st.reasons.forEach(function (r) { why.appendChild(make("li", r)); });
    info.appendChild(why);
    var out = [], inn = [];
    m.transitions.forEach(function (t) {
      var ev = m.events[t[1]];
      var kind = ev.controllable ? "controllable" : "uncontrollable";
      if (t[0] === q) { out.push(ev.label + " → " + m.states[t[2]].name + " (" + kind + ")"); }
      if (t[2] === q) { inn.push(m.states[t[0]].name + " —" + ev.label + "→"); }
    });
    info.appendChild(make("div", "leaving: " + (out.length ? out.join("; ") : "none")));
    info.appendChild(make("div", "entering: " + (inn.length ? inn.join("; ") : "none")));
  }

  // ------------------------------------------------------------------------ search
  function search(model, query) {
    var m = models[model], article = document.getElementById(model);
    var q = query.trim().toLowerCase(), hits = 0;
    article.querySelectorAll(".match").forEach(function (g) { g.classList.remove("match"); });
    if (q) {
      m.states.forEach(function (st, i) {
        if (st.name.toLowerCase().indexOf(q) >= 0 || st.label.toLowerCase().indexOf(q) >= 0) {
          var g = node(model, i);
          if (g) { g.classList.add("match"); hits++; }
        }
      });
      var seen = {};
      m.transitions.forEach(function (t) {
        var ev = m.events[t[1]];
        if (ev.name.toLowerCase().indexOf(q) >= 0 || ev.label.toLowerCase().indexOf(q) >= 0) {
          var g = document.getElementById(t[3]);
          if (g && !seen[t[3]]) { seen[t[3]] = 1; g.classList.add("match"); hits++; }
        }
      });
    }
    text(article.querySelector(".matches"), q ? hits + " match" + (hits === 1 ? "" : "es") : "");
  }

  // -------------------------------------------------------------- witness stepper
  var active = null;  // {w, i, box}
  function clearMarks(model) {
    var article = document.getElementById(model);
    article.querySelectorAll(".cur, .trail").forEach(function (g) {
      g.classList.remove("cur"); g.classList.remove("trail");
    });
  }
  // A lasso goes on for ever: position p past the last step comes round the loop again.
  function index(w, p) {
    var last = w.steps.length - 1;
    if (p <= last || w.loop === null || last === w.loop) { return Math.min(p, last); }
    return w.loop + 1 + ((p - last - 1) % (last - w.loop));
  }
  function draw() {
    var w = active.w, i = index(w, active.i), box = active.box, step = w.steps[i];
    clearMarks(w.model);
    for (var k = 1; k < i; k++) {
      var t = document.getElementById(w.steps[k].edge);
      if (t) { t.classList.add("trail"); }
    }
    var g = node(w.model, step.state);
    if (g) { g.classList.add("cur"); }
    if (step.edge) {
      var e = document.getElementById(step.edge);
      if (e) { e.classList.remove("trail"); e.classList.add("cur"); }
    }
    box.dataset.index = String(i);
    box.dataset.looped = String(active.i > w.steps.length - 1);
    box.dataset.state = step.text;
    box.dataset.edge = step.edge || "";
    var where = "step " + active.i + (w.loop === null ? " of " + (w.steps.length - 1) : "") + ": " + step.text +
      (step.event ? " after " + step.event : " (start)");
    if (w.loop !== null && i >= w.loop) { where += " — in the loop"; }
    text(box.querySelector(".where"), w.title + " · " + where);
  }
  function open(wid) {
    var w = witnesses[wid];
    var box = document.getElementById(w.model + "_stepper");
    box.hidden = false;
    box.dataset.witness = wid;
    active = {w: w, i: 0, box: box};
    draw();
    box.scrollIntoView({block: "nearest"});
  }
  function next() {
    if (!active) { return; }
    var w = active.w, last = w.steps.length - 1;
    if (active.i < last || w.loop !== null) { active.i++; }
    draw();
  }
  function prev() {
    if (!active) { return; }
    if (active.i > 0) { active.i--; }
    draw();
  }

  // --------------------------------------------------------------------- the runs
  function setRun(run, i) {
    var s = run.samples, el = run.el;
    var x = s.x[i], y = s.y[i], h = s.heading[i], L = run.size;
    function pt(d, a) { return [x + d * Math.sin(a), y + d * Math.cos(a)]; }
    var tip = pt(1.6 * L, h), left = pt(L, h + 2.5), right = pt(L, h - 2.5);
    el.vehicle.setAttribute("points", [tip, left, right].map(function (p) { return p.join(","); }).join(" "));
    run.sonars.forEach(function (so, k) {
      var ray = el.rays[k];
      if (!ray) { return; }
      var r = s.ranges[k][i], flat = r * Math.cos(so.pitch);
      var end = pt(flat, h + so.yaw);
      ray.setAttribute("x1", x); ray.setAttribute("y1", y);
      ray.setAttribute("x2", end[0]); ray.setAttribute("y2", end[1]);
    });
    el.cursors.forEach(function (c) {
      var cx = c.x0 + (s.t[i] - run.t0) / (run.t1 - run.t0 || 1) * c.w;
      c.line.setAttribute("x1", cx); c.line.setAttribute("x2", cx);
    });
    var cells = {t: s.t[i].toFixed(1) + " s", position: x.toFixed(1) + ", " + y.toFixed(1) + " m",
                 depth: s.depth[i].toFixed(1) + " m", heading: (h * 180 / Math.PI).toFixed(1) + "°",
                 behaviour: s.behaviour[i], state: s.state[i], supervisor: s.supervisor[i] || "—",
                 sonars: run.sonars.map(function (so, k) { return so.name + " " + s.ranges[k][i].toFixed(1); }).join("  ")};
    Object.keys(cells).forEach(function (k) {
      var td = el.readout.querySelector('[data-field="' + k + '"]');
      if (td) { td.textContent = cells[k]; }
    });
    el.root.dataset.index = String(i);
    el.root.dataset.x = String(x);
    el.root.dataset.y = String(y);
  }
  data.runs.forEach(function (run) {
    var root = document.getElementById(run.id);
    if (!root) { return; }
    var el = {root: root, vehicle: root.querySelector(".vehicle"),
              rays: run.sonars.map(function (so) { return root.querySelector('.ray[data-sonar="' + so.name + '"]'); }),
              readout: root.querySelector(".readout"), cursors: []};
    root.querySelectorAll("line.cursor").forEach(function (line) {
      el.cursors.push({line: line, x0: +line.dataset.x0, w: +line.dataset.w});
    });
    run.el = el;
    var slider = root.querySelector("input.slider");
    slider.addEventListener("input", function () { setRun(run, +slider.value); });
    setRun(run, +slider.value);
  });

  // ---------------------------------------------------------------------- wiring
  data.models.forEach(function (m) {
    var article = document.getElementById(m.id);
    m.states.forEach(function (st, q) {
      var g = node(m.id, q);
      if (g) { g.addEventListener("click", function () { showState(m.id, q); }); }
    });
    var input = article.querySelector("input.search");
    input.addEventListener("input", function () { search(m.id, input.value); });
    var box = document.getElementById(m.id + "_stepper");
    box.querySelector(".next").addEventListener("click", next);
    box.querySelector(".prev").addEventListener("click", prev);
  });
  document.querySelectorAll("button.step-open").forEach(function (b) {
    b.addEventListener("click", function () { open(b.dataset.witness); });
  });
  document.addEventListener("keydown", function (ev) {
    var tag = (ev.target && ev.target.tagName) || "";
    if (tag === "INPUT" || tag === "TEXTAREA") { return; }
    if (ev.key === "ArrowRight" || ev.key === "n") { next(); ev.preventDefault(); }
    if (ev.key === "ArrowLeft" || ev.key === "p") { prev(); ev.preventDefault(); }
  });
  document.body.dataset.ready = "true";
}());
