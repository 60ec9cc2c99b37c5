// PNG figures drawn by gnuplot from the CSV files a run has already written.
//
// gnuplot (Debian's gnuplot-nox, pngcairo terminal) is a separate program: panto writes a
// script beside the figure and runs it, so a user can restyle any figure by editing the script.
// Why gnuplot rather than a plotting library: docs/design_notes.md.
#pragma once

#include <string>
#include <vector>

namespace panto {

struct PlotSeries {
  std::string csv;       // data file (absolute, or relative to the figure's folder)
  std::string x_column;  // header names
  std::string y_column;
  std::string title;
};

struct PlotPanel {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<PlotSeries> series;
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
