// SPDX-License-Identifier: MIT
// drreport: SVG plots of trajectories (equal axis scales, grid, units, start/end markers, heading ticks,
// legend: the paper's Figure 6) and of error against distance travelled (its Figure 5). Plain SVG 1.1 that
// browsers and rsvg-convert render alike; element classes (grid, axis, trajectory, start, end, heading-ticks,
// legend) let tests find the parts. Header-only (see table.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace drreport {

struct PlotLine {
    std::string label;
    std::vector<double> x, y;        // in display units
    std::vector<double> theta_deg;   // heading per point (trajectory plots; may be empty)
    std::vector<std::size_t> breaks; // increasing indices of x, y where a new polyline starts (a new segment)
    std::string color = "#1f77b4";
    bool dashed = false;
    double width_px = 2.0;
};

struct PlotSpec {
    std::string title;
    std::string x_label, y_label;  // with units, e.g. "x (in)"
    bool equal_scales = true;      // trajectory plots: one scale for both axes
    bool markers = true;           // start and end markers
    std::size_t heading_every = 0; // a heading tick every N points (0: none)
    int width_px = 1000, height_px = 720;
    std::string unit;              // length unit of the grid note ("in")
};

inline std::string xml_escape(const std::string& s) {
    std::string o;
    for (char c : s) {
        switch (c) {
        case '&': o += "&amp;"; break;
        case '<': o += "&lt;"; break;
        case '>': o += "&gt;"; break;
        case '"': o += "&quot;"; break;
        case '\'': o += "&apos;"; break;
        default:
            if (static_cast<unsigned char>(c) >= 0x20 || c == '\t') o += c;
        }
    }
    return o;
}

// A "nice" grid step (1, 2 or 5 times a power of ten) giving about `target` intervals over range.
inline double nice_step(double range, double target) {
    if (!(range > 0.0)) return 1.0;
    const double raw = range / target;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    const double m = raw / p;
    return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

inline std::string fmt_num(double v, double step) {
    char b[48];
    const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    std::snprintf(b, sizeof b, "%.*f", decimals, std::fabs(v) < step * 1e-6 ? 0.0 : v);
    return b;
}

inline std::string render_svg(const std::vector<PlotLine>& lines, const PlotSpec& spec) {
    const double ml = 80, mr = 300, mt = 50, mb = 60;  // margins (legend on the right)
    const double pw = spec.width_px - ml - mr, ph = spec.height_px - mt - mb;
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (const auto& l : lines)
        for (std::size_t i = 0; i < l.x.size(); ++i) {
            if (!std::isfinite(l.x[i]) || !std::isfinite(l.y[i])) continue;
            x0 = std::min(x0, l.x[i]);
            x1 = std::max(x1, l.x[i]);
            y0 = std::min(y0, l.y[i]);
            y1 = std::max(y1, l.y[i]);
        }
    if (!std::isfinite(x0)) x0 = x1 = y0 = y1 = 0.0;
    if (!spec.equal_scales) y0 = std::min(y0, 0.0), x0 = std::min(x0, 0.0);
    double rx = x1 - x0, ry = y1 - y0;
    const double span = std::max({rx, ry, 1e-9});
    const double pad = 0.06 * (rx > 0 || ry > 0 ? span : 1.0) + (span < 1e-6 ? 1.0 : 0.0);
    x0 -= spec.equal_scales ? pad : 0.02 * std::max(rx, 1e-9);
    x1 += spec.equal_scales ? pad : 0.02 * std::max(rx, 1e-9);
    y0 -= spec.equal_scales ? pad : 0.0;
    y1 += spec.equal_scales ? pad : 0.06 * std::max(ry, 1e-9);
    if (!(y1 > y0)) y1 = y0 + 1.0;
    if (!(x1 > x0)) x1 = x0 + 1.0;
    double sx = pw / (x1 - x0), sy = ph / (y1 - y0);
    if (spec.equal_scales) {
        // One scale for both axes: the tighter one, and the other range widened about its centre.
        const double s = std::min(sx, sy);
        const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
        x0 = cx - 0.5 * pw / s;
        x1 = cx + 0.5 * pw / s;
        y0 = cy - 0.5 * ph / s;
        y1 = cy + 0.5 * ph / s;
        sx = sy = s;
    }
    auto X = [&](double x) { return ml + (x - x0) * sx; };
    auto Y = [&](double y) { return mt + ph - (y - y0) * sy; };
    const double step_x = spec.equal_scales ? nice_step(std::max(x1 - x0, y1 - y0), 10.0) : nice_step(x1 - x0, 8.0);
    const double step_y = spec.equal_scales ? step_x : nice_step(y1 - y0, 8.0);

    std::string s;
    char b[512];
    std::snprintf(b, sizeof b,
                  "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
                  "font-family=\"DejaVu Sans, Arial, sans-serif\" font-size=\"13\">\n",
                  spec.width_px, spec.height_px, spec.width_px, spec.height_px);
    s += b;
    s += "<title>" + xml_escape(spec.title) + "</title>\n";
    std::snprintf(b, sizeof b, "<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" fill=\"white\"/>\n", spec.width_px, spec.height_px);
    s += b;
    // Grid and tick labels.
    s += "<g class=\"grid\" stroke=\"#d9d9d9\" stroke-width=\"1\">\n";
    std::string labels;
    for (double gx = std::ceil(x0 / step_x) * step_x; gx <= x1 + 1e-9 * step_x; gx += step_x) {
        std::snprintf(b, sizeof b, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", X(gx), mt, X(gx), mt + ph);
        s += b;
        std::snprintf(b, sizeof b, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">%s</text>\n", X(gx), mt + ph + 18,
                      fmt_num(gx, step_x).c_str());
        labels += b;
    }
    for (double gy = std::ceil(y0 / step_y) * step_y; gy <= y1 + 1e-9 * step_y; gy += step_y) {
        std::snprintf(b, sizeof b, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"/>\n", ml, Y(gy), ml + pw, Y(gy));
        s += b;
        std::snprintf(b, sizeof b, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"end\">%s</text>\n", ml - 6, Y(gy) + 4,
                      fmt_num(gy, step_y).c_str());
        labels += b;
    }
    s += "</g>\n<g class=\"axis\" fill=\"#333\">\n";
    std::snprintf(b, sizeof b, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"none\" stroke=\"#333\"/>\n", ml, mt, pw, ph);
    s += b + labels;
    std::snprintf(b, sizeof b, "<text class=\"x-label\" x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" font-size=\"14\">", ml + pw / 2,
                  mt + ph + 42);
    s += b + xml_escape(spec.x_label) + "</text>\n";
    std::snprintf(b, sizeof b,
                  "<text class=\"y-label\" x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" font-size=\"14\" "
                  "transform=\"rotate(-90 %.2f %.2f)\">",
                  22.0, mt + ph / 2, 22.0, mt + ph / 2);
    s += b + xml_escape(spec.y_label) + "</text>\n";
    std::snprintf(b, sizeof b, "<text class=\"title\" x=\"%.2f\" y=\"28\" text-anchor=\"middle\" font-size=\"16\">", ml + pw / 2);
    s += b + xml_escape(spec.title) + "</text>\n</g>\n";

    // Data, clipped to the plot area.
    std::snprintf(b, sizeof b, "<defs><clipPath id=\"plot-area\"><rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/></clipPath></defs>\n",
                  ml, mt, pw, ph);
    s += b;
    const double tick_len = 7.0;  // px
    for (std::size_t li = 0; li < lines.size(); ++li) {
        const PlotLine& l = lines[li];
        std::snprintf(b, sizeof b, "<g class=\"trajectory\" id=\"line-%zu\" clip-path=\"url(#plot-area)\">\n", li);
        s += b;
        s += "<title>" + xml_escape(l.label) + "</title>\n";
        std::snprintf(b, sizeof b, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%.1f\" stroke-linejoin=\"round\"%s points=\"",
                      l.color.c_str(), l.width_px, l.dashed ? " stroke-dasharray=\"7 4\"" : "");
        const std::string polyline_open = b;
        s += polyline_open;
        double lx = NAN, ly = NAN;
        std::size_t next_break = 0;
        for (std::size_t i = 0; i < l.x.size(); ++i) {
            const double px = X(l.x[i]), py = Y(l.y[i]);
            const bool starts = next_break < l.breaks.size() && l.breaks[next_break] == i;
            if (starts) {  // a new segment: a polyline of its own, from its first point
                ++next_break;
                s += "\"/>\n" + polyline_open;
            }
            // Drop points closer than 0.25 px to the last one drawn (keeps 100,000-sample runs small).
            if (i != 0 && !starts && i + 1 != l.x.size() && std::hypot(px - lx, py - ly) < 0.25) continue;
            std::snprintf(b, sizeof b, "%.2f,%.2f ", px, py);
            s += b;
            lx = px;
            ly = py;
        }
        s += "\"/>\n";
        if (spec.heading_every > 0 && l.theta_deg.size() == l.x.size()) {
            // Heading ticks: small arrowheads pointing along the heading (a line along it would hide in the path).
            s += "<g class=\"heading-ticks\" fill=\"" + l.color + "\" stroke=\"black\" stroke-width=\"0.5\">\n";
            for (std::size_t i = spec.heading_every; i < l.x.size(); i += spec.heading_every) {
                const double th = l.theta_deg[i] * 3.14159265358979323846 / 180.0;
                // Forward is (-sin theta, cos theta) in the world frame; SVG's y grows downwards.
                const double fx = -std::sin(th), fy = -std::cos(th);  // forward, in SVG pixels
                const double qx = -fy, qy = fx;                       // perpendicular
                const double cx = X(l.x[i]), cy = Y(l.y[i]);
                std::snprintf(b, sizeof b, "<polygon points=\"%.2f,%.2f %.2f,%.2f %.2f,%.2f\"/>\n", cx + tick_len * fx,
                              cy + tick_len * fy, cx - 0.5 * tick_len * fx + 0.45 * tick_len * qx,
                              cy - 0.5 * tick_len * fy + 0.45 * tick_len * qy, cx - 0.5 * tick_len * fx - 0.45 * tick_len * qx,
                              cy - 0.5 * tick_len * fy - 0.45 * tick_len * qy);
                s += b;
            }
            s += "</g>\n";
        }
        if (spec.markers && !l.x.empty()) {
            // End: a filled square; start: a ring drawn over it, so both show when a path closes.
            std::snprintf(b, sizeof b,
                          "<rect class=\"end\" x=\"%.2f\" y=\"%.2f\" width=\"9\" height=\"9\" fill=\"%s\" stroke=\"black\" "
                          "stroke-width=\"1\"/>\n",
                          X(l.x.back()) - 4.5, Y(l.y.back()) - 4.5, l.color.c_str());
            s += b;
            std::snprintf(b, sizeof b,
                          "<circle class=\"start\" cx=\"%.2f\" cy=\"%.2f\" r=\"8\" fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"3\"/>\n",
                          X(l.x.front()), Y(l.y.front()));
            s += b;
        }
        s += "</g>\n";
    }
    // Legend.
    const double lgx = ml + pw + 20;
    double lgy = mt + 10;
    s += "<g class=\"legend\">\n";
    for (const auto& l : lines) {
        std::snprintf(b, sizeof b, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" stroke-width=\"%.1f\"%s/>\n", lgx,
                      lgy, lgx + 30, lgy, l.color.c_str(), l.width_px, l.dashed ? " stroke-dasharray=\"7 4\"" : "");
        s += b;
        std::snprintf(b, sizeof b, "<text x=\"%.2f\" y=\"%.2f\">", lgx + 38, lgy + 4);
        s += b + xml_escape(l.label) + "</text>\n";
        lgy += 22;
    }
    if (spec.markers) {
        std::snprintf(b, sizeof b,
                      "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"7\" fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"3\"/>"
                      "<text x=\"%.2f\" y=\"%.2f\">start</text>\n",
                      lgx + 15, lgy, lgx + 38, lgy + 4);
        s += b;
        lgy += 22;
        std::snprintf(b, sizeof b,
                      "<rect x=\"%.2f\" y=\"%.2f\" width=\"10\" height=\"10\" fill=\"#999\" stroke=\"black\" stroke-width=\"1\"/>"
                      "<text x=\"%.2f\" y=\"%.2f\">end</text>\n",
                      lgx + 10, lgy - 5, lgx + 38, lgy + 4);
        s += b;
        lgy += 22;
    }
    if (spec.heading_every > 0) {
        std::snprintf(b, sizeof b,
                      "<polygon points=\"%.2f,%.2f %.2f,%.2f %.2f,%.2f\" fill=\"#999\" stroke=\"black\" stroke-width=\"0.5\"/>"
                      "<text x=\"%.2f\" y=\"%.2f\">heading, every %zu samples</text>\n",
                      lgx + 24, lgy, lgx + 8, lgy - 6, lgx + 8, lgy + 6, lgx + 38, lgy + 4, spec.heading_every);
        s += b;
        lgy += 22;
    }
    if (spec.equal_scales) {
        std::snprintf(b, sizeof b, "<text x=\"%.2f\" y=\"%.2f\" fill=\"#555\" font-size=\"11\">equal axis scales; grid %s %s</text>\n", lgx,
                      lgy + 4, fmt_num(step_x, step_x).c_str(), xml_escape(spec.unit).c_str());
        s += b;
    }
    s += "</g>\n</svg>\n";
    return s;
}

}  // namespace drreport
