#include "tools/io/animation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tools/io/report.h"

namespace rfekit::io {
namespace {

const char* KindName(crane::SketchShape::Kind kind) {
  switch (kind) {
    case crane::SketchShape::Kind::kStructure: return "structure";
    case crane::SketchShape::Kind::kRope: return "rope";
    case crane::SketchShape::Kind::kLoad: return "load";
    case crane::SketchShape::Kind::kGround: return "ground";
  }
  return "structure";
}

std::string Number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

// The largest |tip deflection| over the runs (0 when no run records one).
double LargestDeflection(const std::vector<AnimatedRun>& runs) {
  double largest = 0.0;
  for (const auto& r : runs) {
    const auto w = r.trajectory->channels().Find("tip_deflection");
    if (!w) continue;
    for (int i = 0; i < r.trajectory->rows(); ++i) {
      largest = std::max(largest, std::abs(r.trajectory->value(i, *w)));
    }
  }
  return largest;
}

}  // namespace

Animation AnimateRuns(const crane::CraneDefinition& crane, const std::vector<AnimatedRun>& runs,
                      int max_frames) {
  Animation a;
  if (runs.empty() || runs.front().trajectory == nullptr || runs.front().trajectory->rows() < 2) {
    return a;
  }
  // Magnified so that the largest deflection shows as 4 % of the boom's length (1 ... 1000).
  const double length = crane.Boom() != nullptr ? crane.Boom()->Length() : 1.0;
  const double largest = LargestDeflection(runs);
  a.magnify = largest > 0.0 ? std::clamp(0.04 * length / largest, 1.0, 1000.0) : 1.0;
  a.magnify = std::pow(10.0, std::floor(std::log10(a.magnify) * 2.0) / 2.0);  // 1, 3.16, 10, ...
  a.magnify = std::round(a.magnify);

  const crane::Trajectory& clock = *runs.front().trajectory;
  const double t0 = clock.time(0), t1 = clock.time(clock.rows() - 1);
  const int frames = std::max(2, std::min(max_frames, clock.rows()));
  std::vector<double> times(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) times[static_cast<std::size_t>(f)] = t0 + (t1 - t0) * f / (frames - 1);

  // Frames of every run; the bounding box of all of them.
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  std::vector<std::vector<std::vector<crane::SketchShape>>> sketches(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const crane::Trajectory& tr = *runs[r].trajectory;
    int row = 0;
    for (const double t : times) {
      while (row + 1 < tr.rows() && tr.time(row + 1) <= t + 1e-12) ++row;
      sketches[r].push_back(crane.Sketch(tr, row, a.magnify));
      if (sketches[r].back().empty()) return a;  // the kind draws nothing
      for (const auto& shape : sketches[r].back()) {
        for (const auto& p : shape.points) {
          xmin = std::min(xmin, p.x());
          xmax = std::max(xmax, p.x());
          ymin = std::min(ymin, p.y());
          ymax = std::max(ymax, p.y());
        }
      }
    }
  }
  const double margin = 0.06 * std::max(xmax - xmin, ymax - ymin);
  xmin -= margin, xmax += margin, ymin -= margin, ymax += margin;
  const double block = 0.015 * std::max(xmax - xmin, ymax - ymin);  // the load's half size

  std::string html = "<div class=\"animation\">\n<div class=\"panels\">\n";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    html += "<figure class=\"panel\"><svg id=\"anim" + std::to_string(r) + "\" viewBox=\"" +
            Number(xmin) + " " + Number(-ymax) + " " + Number(xmax - xmin) + " " +
            Number(ymax - ymin) + "\" preserveAspectRatio=\"xMidYMid meet\">\n"
            "<g transform=\"scale(1,-1)\">\n";
    for (std::size_t s = 0; s < sketches[r].front().size(); ++s) {
      const auto& shape = sketches[r].front()[s];
      if (shape.kind == crane::SketchShape::Kind::kLoad) {
        html += "<rect class=\"load\" data-shape=\"" + std::to_string(s) + "\" width=\"" +
                Number(2 * block) + "\" height=\"" + Number(2 * block) + "\"/>\n";
      } else {
        html += std::string("<polyline class=\"") + KindName(shape.kind) + "\" data-shape=\"" +
                std::to_string(s) + "\"/>\n";
      }
    }
    html += "</g></svg><figcaption>" + HtmlEscape(runs[r].title) + "</figcaption></figure>\n";
  }
  html += "</div>\n<div class=\"controls\"><button type=\"button\" id=\"anim-play\">Pause</button> "
          "<input type=\"range\" id=\"anim-slider\" min=\"0\" max=\"" +
          std::to_string(frames - 1) + "\" value=\"0\" aria-label=\"time\"> "
          "<span id=\"anim-time\">t = 0 s</span></div>\n";
  // The frames: A.t[f], A.runs[r][f][s] = flat [x0, y0, x1, y1, ...] of shape s.
  html += "<script>\nconst A = {b: " + Number(block) + ", t: [";
  for (int f = 0; f < frames; ++f) {
    if (f) html += ',';
    html += Number(times[static_cast<std::size_t>(f)]);
  }
  html += "], runs: [";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    html += r ? ",\n[" : "\n[";
    for (int f = 0; f < frames; ++f) {
      html += f ? ",[" : "[";
      const auto& frame = sketches[r][static_cast<std::size_t>(f)];
      for (std::size_t s = 0; s < frame.size(); ++s) {
        html += s ? ",[" : "[";
        for (std::size_t k = 0; k < frame[s].points.size(); ++k) {
          if (k) html += ',';
          html += Number(frame[s].points[k].x());
          html += ',';
          html += Number(frame[s].points[k].y());
        }
        html += "]";
      }
      html += "]";
    }
    html += "]";
  }
  html += "]};\n"
          "(function () {\n"
          "  const slider = document.getElementById('anim-slider');\n"
          "  const label = document.getElementById('anim-time');\n"
          "  const button = document.getElementById('anim-play');\n"
          "  let frame = 0, playing = true;\n"
          "  function draw(f) {\n"
          "    A.runs.forEach(function (run, r) {\n"
          "      const svg = document.getElementById('anim' + r);\n"
          "      run[f].forEach(function (xy, s) {\n"
          "        const el = svg.querySelector('[data-shape=\"' + s + '\"]');\n"
          "        if (el.tagName === 'rect') {\n"
          "          el.setAttribute('x', xy[0] - A.b); el.setAttribute('y', xy[1] - A.b);\n"
          "        } else {\n"
          "          let p = '';\n"
          "          for (let k = 0; k < xy.length; k += 2) p += xy[k] + ',' + xy[k + 1] + ' ';\n"
          "          el.setAttribute('points', p);\n"
          "        }\n"
          "      });\n"
          "    });\n"
          "    slider.value = f;\n"
          "    label.textContent = 't = ' + A.t[f].toFixed(2) + ' s';\n"
          "  }\n"
          "  slider.addEventListener('input', function () { frame = +slider.value; draw(frame); });\n"
          "  button.addEventListener('click', function () {\n"
          "    playing = !playing; button.textContent = playing ? 'Pause' : 'Play';\n"
          "  });\n"
          "  const step = 1000 * (A.t[A.t.length - 1] - A.t[0]) / (A.t.length - 1);\n"
          "  setInterval(function () {\n"
          "    if (!playing) return;\n"
          "    frame = (frame + 1) % A.t.length; draw(frame);\n"
          "  }, Math.max(20, step));\n"
          "  draw(0);\n"
          "})();\n</script>\n</div>\n";
  a.html = std::move(html);
  a.frames = frames;
  return a;
}

}  // namespace rfekit::io
