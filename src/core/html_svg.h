// Building blocks of binpick's self-contained HTML reports (the experiment report and the
// benchmark report): HTML escaping, fixed-point numbers, and a minimal SVG writer with
// linear scales, "nice" ticks and axes. The plots are a handful of lines, rectangles,
// circles, polylines and text, so a string builder is all that is needed. `extra`
// attributes are written verbatim and are only ever constants or escaped text.
// Internal header.
#pragma once

#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace binpick::html {

std::string escape(std::string_view text);

// Fixed-point text; "n/a" for values that are not finite (an undefined statistic), and
// never "-0.000" (reads as a sign error in a table).
std::string fixed(double v, int digits);

struct Point {
  double x = 0, y = 0;
};

class Svg {
 public:
  Svg(int width, int height, const std::string& label, const std::string& css_class);
  void raw(const std::string& s) { out_ << s; }
  void line(double x1, double y1, double x2, double y2, const std::string& extra);
  void rect(double x, double y, double w, double h, const std::string& extra);
  // A circle with an optional tooltip (escaped here).
  void circle(double cx, double cy, double r, const std::string& extra, const std::string& tooltip = "");
  void polyline(const std::vector<Point>& pts, const std::string& extra) { shape("polyline", pts, extra); }
  void polygon(const std::vector<Point>& pts, const std::string& extra) { shape("polygon", pts, extra); }
  // `text` is escaped here.
  void text(double x, double y, const std::string& text, const std::string& extra = "");
  std::string finish();

 private:
  void shape(const char* name, const std::vector<Point>& pts, const std::string& extra);
  std::ostringstream out_;
};

// Linear map from data to pixels.
struct Scale {
  double d0 = 0, d1 = 1, r0 = 0, r1 = 1;
  double operator()(double v) const { return d1 == d0 ? r0 : r0 + (v - d0) * (r1 - r0) / (d1 - d0); }
};

// A rectangular plot area with its x and y scales (y grows upwards in data).
struct PlotArea {
  double left, top, width, height;
  Scale x, y;
  PlotArea(double left_, double top_, double width_, double height_, double x0, double x1, double y0, double y1)
      : left(left_), top(top_), width(width_), height(height_),
        x{x0, x1, left_, left_ + width_}, y{y0, y1, top_ + height_, top_} {}
  double bottom() const { return top + height; }
  double right() const { return left + width; }
};

// Ticks at 1, 2 or 5 times a power of ten, about `target` of them, inside [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target, double* step_out = nullptr);
// Decimals that show a tick step exactly.
int digits_for_step(double step);

// Axes with ticks, grid lines and labels along the left and bottom of `area`.
void draw_axes(Svg& svg, const PlotArea& area, const std::string& x_label, const std::string& y_label,
               int x_target = 8, int y_target = 5);

// The start of a report: doctype, a Content-Security-Policy that forbids every fetch
// (the report must read the same offline and on any machine), the title (escaped here),
// the shared style sheet plus `extra_css`, and the opening <body><main>. The caller
// ends the document with document_tail().
std::string document_head(const std::string& title, const std::string& extra_css);
inline const char* document_tail() { return "</main>\n</body>\n</html>\n"; }

// A legend entry: a short line or swatch in `colour`, then the text.
void legend_entry(Svg& svg, double x, double y, const std::string& colour, const std::string& text, bool swatch);

}  // namespace binpick::html
