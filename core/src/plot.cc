#include "panto/core/plot.h"

#include <algorithm>
#include <cstdio>

#include <cstdlib>
#include <filesystem>

#include "panto/core/io.h"

namespace fs = std::filesystem;

namespace panto {

namespace {
// gnuplot single-quoted string: a quote is doubled.
std::string Quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}
// POSIX shell single-quoted word.
std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
std::string Number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

}  // namespace

bool GnuplotAvailable() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

std::string QuoteGnuplot(const std::string& text) { return Quote(text); }

std::string PlotPng(const std::string& png_path, const std::vector<PlotPanel>& panels, int width_px,
                    int panel_height_px) {
  const int height = panel_height_px * static_cast<int>(panels.size());
  std::string gp;
  gp += "set datafile separator ','\nset datafile columnheaders\nset grid\n";
  // The legend beside the panel, never over the curves.
  gp += "set key outside right top vertical\n";
  if (panels.size() > 1) gp += "set multiplot layout " + std::to_string(panels.size()) + ",1\n";
  for (const auto& panel : panels) {
    gp += "set title " + Quote(panel.title) + " noenhanced\n";
    gp += "set xlabel " + Quote(panel.x_label) + " noenhanced\nset ylabel " + Quote(panel.y_label) +
          " noenhanced\n";
    gp += panel.log_x ? "set logscale x\n" : "unset logscale x\n";
    gp += panel.log_y ? "set logscale y\nset format y '10^{%L}'\n"
                      : "unset logscale y\nset format y '%g'\n";
    gp += panel.x_max > panel.x_min
              ? "set xrange [" + Number(panel.x_min) + ":" + Number(panel.x_max) + "]\n"
              : "set xrange [*:*]\n";
    gp += "unset arrow\nunset label\n";
    for (const auto& m : panel.marks) {
      gp += "set arrow from " + Number(m.at) + ", graph 0 to " + Number(m.at) +
            ", graph 1 nohead dt 3 lw 1.5 lc rgb 'gray40'\n";
      gp += "set label " + Quote(m.title) + " at " + Number(m.at) +
            ", graph 1.04 center noenhanced textcolor rgb 'gray30'\n";
    }
    auto column = [](const std::string& name, double scale) {
      return scale == 1.0 ? Quote(name) : "(column(" + Quote(name) + ") * " + Number(scale) + ")";
    };
    gp += "plot ";
    for (size_t i = 0; i < panel.series.size(); ++i) {
      const auto& s = panel.series[i];
      gp += (i ? ", \\\n     " : "") + Quote(s.csv) + " using " + column(s.x_column, s.x_scale) +
            ":" + column(s.y_column, s.y_scale) + " with lines lw 1.2 title " + Quote(s.title) +
            " noenhanced";
    }
    const char* colours[] = {"'black'", "'dark-orange'", "'dark-orange'", "'red'", "'red'"};
    for (size_t i = 0; i < panel.levels.size(); ++i)
      gp += ", \\\n     " + Number(panel.levels[i].at) + " with lines dt 2 lw 1.5 lc rgb " +
            colours[std::min<size_t>(i, 4)] + " title " + Quote(panel.levels[i].title) +
            " noenhanced";
    gp += "\n";
  }
  if (panels.size() > 1) gp += "unset multiplot\n";
  return RenderGnuplot(png_path, gp, width_px, height);
}

std::string RenderGnuplot(const std::string& png_path, const std::string& body, int width_px,
                          int height_px) {
  if (!GnuplotAvailable()) return "gnuplot not found (install gnuplot-nox)";
  const std::string temp_png = TempPathFor(png_path);
  const std::string script_path = fs::path(png_path).replace_extension(".gp").string();
  std::string gp;
  gp += "# Figure script written by panto; run `gnuplot " +
        fs::path(script_path).filename().string() + "` in this folder to redraw.\n";
  gp += "set terminal pngcairo size " + std::to_string(width_px) + "," + std::to_string(height_px) +
        " font 'Sans,10'\n";
  gp += "set output " + Quote(fs::path(png_path).filename().string()) + "\n";
  gp += body;
  WriteTextFileAtomic(script_path, gp);

  // gnuplot writes the PNG under its final name inside a scratch copy of the script that
  // targets the temporary name; the final name appears only by rename.
  std::string scratch = gp;
  const std::string final_line = "set output " + Quote(fs::path(png_path).filename().string());
  scratch.replace(scratch.find(final_line), final_line.size(),
                  "set output " + Quote(fs::path(temp_png).filename().string()));
  const std::string scratch_path = TempPathFor(script_path);
  WriteTextFileAtomic(scratch_path, scratch);
  const std::string dir = fs::path(png_path).parent_path().string();
  const std::string command = "cd " + ShellQuote(dir.empty() ? "." : dir) + " && gnuplot " +
                              ShellQuote(fs::path(scratch_path).filename().string()) +
                              " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  std::error_code ec;
  fs::remove(scratch_path, ec);
  if (status != 0 || !fs::exists(temp_png)) {
    fs::remove(temp_png, ec);
    return "gnuplot failed on " + script_path;
  }
  CommitRename(temp_png, png_path);
  return "";
}

}  // namespace panto
