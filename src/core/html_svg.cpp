#include "core/html_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace binpick::html {

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  return s;
}

namespace {
std::string n(double v) { return fixed(v, 1); }
}  // namespace

Svg::Svg(int width, int height, const std::string& label, const std::string& css_class) {
  out_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"" << css_class << "\" width=\"" << width << "\" height=\""
       << height << "\" viewBox=\"0 0 " << width << ' ' << height << "\" role=\"img\" aria-label=\"" << escape(label)
       << "\">\n";
}

void Svg::line(double x1, double y1, double x2, double y2, const std::string& extra) {
  out_ << "<line x1=\"" << n(x1) << "\" y1=\"" << n(y1) << "\" x2=\"" << n(x2) << "\" y2=\"" << n(y2) << "\" " << extra
       << "/>\n";
}

void Svg::rect(double x, double y, double w, double h, const std::string& extra) {
  out_ << "<rect x=\"" << n(x) << "\" y=\"" << n(y) << "\" width=\"" << n(std::max(0.0, w)) << "\" height=\""
       << n(std::max(0.0, h)) << "\" " << extra << "/>\n";
}

void Svg::circle(double cx, double cy, double r, const std::string& extra, const std::string& tooltip) {
  out_ << "<circle cx=\"" << n(cx) << "\" cy=\"" << n(cy) << "\" r=\"" << n(r) << "\" " << extra;
  if (tooltip.empty()) {
    out_ << "/>\n";
  } else {
    out_ << "><title>" << escape(tooltip) << "</title></circle>\n";
  }
}

void Svg::text(double x, double y, const std::string& text, const std::string& extra) {
  out_ << "<text x=\"" << n(x) << "\" y=\"" << n(y) << "\" " << extra << ">" << escape(text) << "</text>\n";
}

std::string Svg::finish() {
  out_ << "</svg>\n";
  return out_.str();
}

void Svg::shape(const char* name, const std::vector<Point>& pts, const std::string& extra) {
  if (pts.empty()) return;
  out_ << '<' << name << " points=\"";
  for (size_t i = 0; i < pts.size(); ++i) out_ << (i ? " " : "") << n(pts[i].x) << ',' << n(pts[i].y);
  out_ << "\" " << extra << "/>\n";
}

std::vector<double> nice_ticks(double lo, double hi, int target, double* step_out) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step) ticks.push_back(t);
  if (step_out) *step_out = step;
  return ticks;
}

int digits_for_step(double step) { return step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9)); }

void draw_axes(Svg& svg, const PlotArea& area, const std::string& x_label, const std::string& y_label, int x_target,
               int y_target) {
  double xstep = 1, ystep = 1;
  const auto xt = nice_ticks(std::min(area.x.d0, area.x.d1), std::max(area.x.d0, area.x.d1), x_target, &xstep);
  const auto yt = nice_ticks(std::min(area.y.d0, area.y.d1), std::max(area.y.d0, area.y.d1), y_target, &ystep);
  for (double t : yt) {
    const double py = area.y(t);
    svg.line(area.left, py, area.right(), py, "class=\"grid\"");
    svg.text(area.left - 6, py + 4, fixed(t, digits_for_step(ystep)), "class=\"tick\" text-anchor=\"end\"");
  }
  for (double t : xt) {
    const double px = area.x(t);
    svg.line(px, area.bottom(), px, area.bottom() + 5, "class=\"axis\"");
    svg.text(px, area.bottom() + 18, fixed(t, digits_for_step(xstep)), "class=\"tick\" text-anchor=\"middle\"");
  }
  svg.line(area.left, area.bottom(), area.right(), area.bottom(), "class=\"axis\"");
  svg.line(area.left, area.top, area.left, area.bottom(), "class=\"axis\"");
  svg.text(area.left + area.width / 2, area.bottom() + 36, x_label, "class=\"label\" text-anchor=\"middle\"");
  const double ly = area.top + area.height / 2;
  svg.text(area.left - 48, ly, y_label,
           "class=\"label\" text-anchor=\"middle\" transform=\"rotate(-90 " + fixed(area.left - 48, 1) + ' ' +
               fixed(ly, 1) + ")\"");
}

void legend_entry(Svg& svg, double x, double y, const std::string& colour, const std::string& text, bool swatch) {
  if (swatch) {
    svg.rect(x, y - 9, 14, 10, "fill=\"" + colour + "\"");
  } else {
    svg.line(x, y - 4, x + 18, y - 4, "stroke=\"" + colour + "\" stroke-width=\"2.5\"");
  }
  svg.text(x + 24, y, text, "class=\"legend\"");
}

namespace {
const char* const kBaseStyle = R"(
body { font-family: "DejaVu Sans", "Liberation Sans", Arial, sans-serif; color: #222; background: #fff;
       margin: 0; padding: 24px; }
main { max-width: 1080px; margin: 0 auto; }
h1 { font-size: 24px; margin: 0 0 4px; }
h2 { font-size: 18px; margin: 28px 0 8px; border-bottom: 1px solid #ccd; padding-bottom: 4px; }
p.sub, p.note { color: #555; font-size: 13px; margin: 4px 0 10px; max-width: 1040px; }
dl.facts { display: grid; grid-template-columns: repeat(4, 1fr); gap: 8px 16px; margin: 14px 0; }
dl.facts div { background: #f3f5f9; border-radius: 4px; padding: 6px 10px; }
dt { font-size: 11px; text-transform: uppercase; color: #667; letter-spacing: 0.04em; }
dd { margin: 2px 0 0; font-size: 15px; font-variant-numeric: tabular-nums; overflow-wrap: anywhere; }
table { border-collapse: collapse; margin: 8px 0 12px; font-size: 14px; font-variant-numeric: tabular-nums; }
th, td { padding: 5px 12px; border-bottom: 1px solid #dde; text-align: right; }
thead th { border-bottom: 2px solid #99a; background: #f3f5f9; }
tbody th, thead th:first-child { text-align: left; font-weight: 600; }
tr.total td, tr.total th { border-top: 2px solid #99a; font-weight: 600; }
p.verdict { font-size: 14px; padding: 8px 12px; border-left: 4px solid #999; background: #f7f7f7; max-width: 1020px; }
p.verdict.yes { border-left-color: #1a9850; }
p.verdict.no { border-left-color: #d73027; }
svg { display: block; margin: 6px 0 14px; max-width: 100%; height: auto; font-family: inherit; }
svg text { fill: #222; }
.tick { font-size: 11px; fill: #444; }
.label { font-size: 12px; }
.legend { font-size: 12px; }
.grid { stroke: #e3e6ec; stroke-width: 1; }
.axis { stroke: #333; stroke-width: 1; }
)";
}  // namespace

std::string document_head(const std::string& title, const std::string& extra_css) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         escape(title) + "</title>\n<style>" + kBaseStyle + extra_css + "</style>\n</head>\n<body>\n<main>\n";
}

}  // namespace binpick::html
