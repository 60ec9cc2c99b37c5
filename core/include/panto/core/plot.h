// PNG figures drawn by gnuplot from the CSV files a run has already written.
//
// gnuplot (Debian's gnuplot-nox, pngcairo terminal) is a separate program: panto writes a
// script beside the figure and runs it, so a user can restyle any figure by editing the script.
// Why gnuplot rather than a plotting library: docs/design_notes.md.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace panto {

struct PlotSeries {
  PlotSeries() = default;
  PlotSeries(std::string csv_, std::string x, std::string y, std::string title_,
             double x_scale_ = 1.0, double y_scale_ = 1.0)
      : csv(std::move(csv_)),
        x_column(std::move(x)),
        y_column(std::move(y)),
        title(std::move(title_)),
        x_scale(x_scale_),
        y_scale(y_scale_) {}
  std::string csv;       // data file (absolute, or relative to the figure's folder)
  std::string x_column;  // header names
  std::string y_column;
  std::string title;
  double x_scale = 1.0, y_scale = 1.0;  // plotted = column * scale (m to mm: 1000)
};

// A horizontal level (a limit, a mean) or a vertical mark (a tunnel portal) on a panel.
struct PlotLine {
  double at = 0;
  std::string title;
};

struct PlotPanel {
  PlotPanel() = default;
  PlotPanel(std::string title_, std::string x, std::string y, bool log_x_ = false,
            bool log_y_ = false, std::vector<PlotSeries> series_ = {})
      : title(std::move(title_)),
        x_label(std::move(x)),
        y_label(std::move(y)),
        log_x(log_x_),
        log_y(log_y_),
        series(std::move(series_)) {}
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<PlotSeries> series;
  std::vector<PlotLine> levels;  // dashed horizontal lines, in the legend
  std::vector<PlotLine> marks;   // dotted vertical lines, labelled at the top
  double x_min = 0, x_max = 0;   // the x range when x_max > x_min, else automatic
};

// Draws the panels one above the other into `png_path` (written under a temporary name and
// renamed). Returns "" on success, else why no figure was made (gnuplot missing or failing);
// a missing figure is a warning for the caller to report, not a failed run.
std::string PlotPng(const std::string& png_path, const std::vector<PlotPanel>& panels,
                    int width_px = 1100, int panel_height_px = 330);

// Writes `png_path`'s script (the PNG terminal and output, then `body`: the commands that draw
// the figure, data files named relative to the figure's folder) beside it and runs it; the PNG
// appears under its name only when gnuplot has finished. Returns "" or why there is no figure.
std::string RenderGnuplot(const std::string& png_path, const std::string& body, int width_px,
                          int height_px);
// A gnuplot single-quoted string.
std::string QuoteGnuplot(const std::string& text);

// Whether gnuplot can be run.
bool GnuplotAvailable();

}  // namespace panto
