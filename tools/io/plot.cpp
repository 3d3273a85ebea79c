#include "tools/io/plot.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <functional>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "tools/io/output.h"

namespace rfekit::io {
namespace {

std::string Quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\n') {  // a line break: gnuplot's escape in a double-quoted string
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// `text` broken at spaces into lines of at most `width` characters, joined by gnuplot's "\n"
// (inside a double-quoted string): long titles are not cut off at the frame.
std::string Wrapped(const std::string& text, std::size_t width) {
  std::string out, line;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    start = end + 1;
  }
  return out + line;
}

}  // namespace

bool GnuplotAvailable() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

std::string GnuplotScript(const PlotSpec& spec, const std::filesystem::path& png) {
  std::ostringstream s;
  s << "set terminal pngcairo size " << spec.width << "," << spec.height
    << " enhanced font 'Sans,11'\n";
  s << "set output " << Quote(png.string()) << "\n";
  // Text is plain (noenhanced): labels such as "dl / dl_stat" hold underscores. The legend goes
  // under the plot, so that it neither narrows the plot nor covers its curves.
  const std::size_t title_width = static_cast<std::size_t>(spec.width / 9);
  s << "set title " << Quote(Wrapped(spec.title, title_width)) << " noenhanced\n";
  s << "set xlabel " << Quote(spec.x_label) << " noenhanced\nset ylabel " << Quote(spec.y_label)
    << " noenhanced\n";
  s << "set grid\nset key outside below center horizontal maxrows 2\n";
  if (spec.log_x) s << "set logscale x\n";
  if (spec.log_y) s << "set logscale y\n";
  for (size_t i = 0; i < spec.series.size(); ++i) {
    const auto& series = spec.series[i];
    s << "$d" << i << " << EOD\n";
    for (size_t k = 0; k < series.x.size() && k < series.y.size(); ++k) {
      s << FormatDouble(series.x[k]) << " " << FormatDouble(series.y[k]) << "\n";
    }
    s << "EOD\n";
  }
  s << "plot ";
  for (size_t i = 0; i < spec.series.size(); ++i) {
    if (i) s << ", \\\n     ";
    // Series titles are plain text (model names hold underscores); axis labels stay enhanced.
    s << "$d" << i << " using 1:2 with " << spec.series[i].style << " title "
      << Quote(spec.series[i].title) << " noenhanced";
  }
  s << "\nunset output\n";
  return s.str();
}

std::string GnuplotGridScript(const GridPlotSpec& spec, const std::filesystem::path& png) {
  std::ostringstream s;
  s << "set terminal pngcairo size " << spec.width << "," << spec.height
    << " enhanced font 'Sans,11'\n";
  s << "set output " << Quote(png.string()) << "\n";
  s << "set title " << Quote(spec.title) << " noenhanced\n";
  s << "set xlabel " << Quote(spec.x_label) << " noenhanced\nset ylabel " << Quote(spec.y_label)
    << " noenhanced\n";
  s << "set cblabel " << Quote(spec.value_label) << " noenhanced\n";
  s << "set grid\nset key above\nset palette rgb 33,13,10\nset offsets graph 0.08, graph 0.08, graph 0.08, graph 0.08\n";
  s << "$d << EOD\n";
  bool any = false, any_marked = false;
  for (size_t k = 0; k < spec.x.size() && k < spec.y.size() && k < spec.value.size(); ++k) {
    if (!std::isfinite(spec.value[k])) continue;
    const bool m = k < spec.marked.size() && spec.marked[k];
    s << FormatDouble(spec.x[k]) << " " << FormatDouble(spec.y[k]) << " "
      << FormatDouble(spec.value[k]) << " " << (m ? 1 : 0) << "\n";
    any = true;
    any_marked = any_marked || m;
  }
  s << "EOD\n";
  if (!any) return {};
  s << "plot $d using 1:2:3 with points pt 5 ps 6 lc palette notitle, \\\n"
       "     $d using 1:2:(sprintf('%.4g', $3)) with labels offset 0,-2.2 notitle";
  if (any_marked) {
    s << ", \\\n     $d using 1:($4 > 0 ? $2 : 1/0) with points pt 2 ps 3 lw 2 lc rgb 'black' title "
      << Quote(spec.marked_title);
  }
  s << "\nunset output\n";
  return s.str();
}

namespace {

// Runs gnuplot on `script(temporary)` and renames the temporary over `png` when it succeeds.
bool RunGnuplot(const std::function<std::string(const std::filesystem::path&)>& script_for,
                const std::filesystem::path& png, std::string* error);

}  // namespace

bool RenderPlot(const PlotSpec& spec, const std::filesystem::path& png, std::string* error) {
  if (spec.series.empty()) {
    if (error) *error = "nothing to plot";
    return false;
  }
  return RunGnuplot([&](const std::filesystem::path& tmp) { return GnuplotScript(spec, tmp); }, png,
                    error);
}

bool RenderGridPlot(const GridPlotSpec& spec, const std::filesystem::path& png, std::string* error) {
  if (GnuplotGridScript(spec, png).empty()) {
    if (error) *error = "nothing to plot";
    return false;
  }
  return RunGnuplot([&](const std::filesystem::path& tmp) { return GnuplotGridScript(spec, tmp); },
                    png, error);
}

namespace {

bool RunGnuplot(const std::function<std::string(const std::filesystem::path&)>& script_for,
                const std::filesystem::path& png, std::string* error) {
  if (!GnuplotAvailable()) {
    if (error) *error = "gnuplot not found (install Debian's gnuplot-nox)";
    return false;
  }
  EnsureDirectory(png.parent_path());
  // gnuplot writes a temporary name in the destination folder; renamed when complete.
  const std::filesystem::path tmp = TemporaryPathFor(png);
  const std::string script = script_for(tmp);
  // gnuplot runs as a child reading the script on stdin; the temporary and the child are
  // registered with the interrupt handler, so an interrupted run leaves neither behind.
  PendingTemporary pending(tmp);
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) {
    if (error) *error = "cannot start gnuplot";
    return false;
  }
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    if (error) *error = "cannot start gnuplot";
    return false;
  }
  if (child == 0) {
    ::dup2(pipe_fds[0], STDIN_FILENO);
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (null_fd >= 0) {
      ::dup2(null_fd, STDOUT_FILENO);
      ::dup2(null_fd, STDERR_FILENO);
    }
    ::execlp("gnuplot", "gnuplot", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  pending.SetWriter(child);
  ::close(pipe_fds[0]);
  size_t written = 0;
  while (written < script.size()) {
    const ssize_t n = ::write(pipe_fds[1], script.data() + written, script.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    written += static_cast<size_t>(n);
  }
  ::close(pipe_fds[1]);
  int wait_status = 0;
  while (::waitpid(child, &wait_status, 0) < 0 && errno == EINTR) {
  }
  pending.SetWriter(0);
  const int status = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 1;
  std::error_code ec;
  if (status != 0 || !std::filesystem::exists(tmp, ec)) {
    std::filesystem::remove(tmp, ec);
    if (error) *error = "gnuplot failed drawing '" + png.string() + "'";
    return false;
  }
  std::filesystem::rename(tmp, png, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    if (error) *error = "cannot rename plot to '" + png.string() + "': " + ec.message();
    return false;
  }
  return true;
}

}  // namespace

}  // namespace rfekit::io
