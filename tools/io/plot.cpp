#include "tools/io/plot.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <thread>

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

// One gnuplot process drawing one figure: its script in a temporary file beside the figure,
// the figure into a temporary renamed over the destination when gnuplot succeeds. The
// temporaries and the child are registered with the interrupt handler, so an interrupted run
// leaves none of them behind. Jobs are started and finished by one thread (several at once for
// RenderPlots): a second thread could create a file or a child while the handler runs.
class GnuplotJob {
 public:
  GnuplotJob(const std::filesystem::path& png, const std::filesystem::path& tmp,
             const std::filesystem::path& script)
      : png_(png), tmp_(tmp), script_(script), pending_(tmp), pending_script_(script) {}
  GnuplotJob(const GnuplotJob&) = delete;
  GnuplotJob& operator=(const GnuplotJob&) = delete;
  ~GnuplotJob() {  // an unfinished job (an exception) leaves neither temporary behind
    std::error_code ec;
    if (child_ > 0) Wait();
    std::filesystem::remove(script_, ec);
    std::filesystem::remove(tmp_, ec);
  }

  // Writes the script and starts gnuplot on it; false with `error` set when it cannot.
  bool Start(const std::string& script, std::string* error) {
    {
      std::ofstream out(script_, std::ios::binary);
      out << script;
      out.close();
      if (!out) {
        *error = "cannot write the gnuplot script '" + script_.string() + "'";
        return false;
      }
    }
    const char* script_name = script_.c_str();
    const pid_t child = ::fork();
    if (child < 0) {
      *error = "cannot start gnuplot";
      return false;
    }
    if (child == 0) {
      const int null_fd = ::open("/dev/null", O_RDWR);
      if (null_fd >= 0) {
        ::dup2(null_fd, STDIN_FILENO);
        ::dup2(null_fd, STDOUT_FILENO);
        ::dup2(null_fd, STDERR_FILENO);
      }
      ::execlp("gnuplot", "gnuplot", script_name, static_cast<char*>(nullptr));
      ::_exit(127);
    }
    child_ = child;
    pending_.SetWriter(child);
    return true;
  }

  // Waits for gnuplot and moves the figure into place; false with `error` set when it failed.
  bool Finish(std::string* error) {
    const int status = Wait();
    std::error_code ec;
    std::filesystem::remove(script_, ec);
    if (status != 0 || !std::filesystem::exists(tmp_, ec)) {
      std::filesystem::remove(tmp_, ec);
      *error = "gnuplot failed drawing '" + png_.string() + "'";
      return false;
    }
    std::filesystem::rename(tmp_, png_, ec);
    if (ec) {
      std::filesystem::remove(tmp_, ec);
      *error = "cannot rename plot to '" + png_.string() + "': " + ec.message();
      return false;
    }
    return true;
  }

 private:
  int Wait() {
    int wait_status = 0;
    while (::waitpid(child_, &wait_status, 0) < 0 && errno == EINTR) {
    }
    child_ = 0;
    pending_.SetWriter(0);
    return WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 1;
  }

  std::filesystem::path png_, tmp_, script_;
  PendingTemporary pending_, pending_script_;
  pid_t child_ = 0;
};

// Draws every figure (script_for(i, temporary) its script), up to `concurrency` gnuplot processes
// at once, from this thread alone; one message per figure ("" when drawn).
std::vector<std::string> RunGnuplots(
    const std::vector<std::filesystem::path>& pngs,
    const std::function<std::string(size_t, const std::filesystem::path&)>& script_for,
    int concurrency) {
  std::vector<std::string> errors(pngs.size());
  if (pngs.empty()) return errors;
  if (!GnuplotAvailable()) {
    for (std::string& e : errors) e = "gnuplot not found (install Debian's gnuplot-nox)";
    return errors;
  }
  if (concurrency <= 0) concurrency = static_cast<int>(std::thread::hardware_concurrency());
  const size_t at_once = static_cast<size_t>(std::max(concurrency, 1));
  // Jobs in flight, oldest first: job i finishes before job i + at_once starts.
  std::vector<std::unique_ptr<GnuplotJob>> jobs(pngs.size());
  size_t started = 0;
  for (size_t i = 0; i < pngs.size(); ++i) {
    while (started < pngs.size() && started < i + at_once) {
      const std::filesystem::path& png = pngs[started];
      EnsureDirectory(png.parent_path());
      // gnuplot reads the script from a file: a script on its standard input it reads byte by
      // byte, one system call each, which for the study's datablocks (about 1 MB) took over a
      // second against 0.1 s from a file. Absolute, so that a folder named "-..." is no option.
      std::filesystem::path script = png;
      script += ".gp";
      script = std::filesystem::absolute(TemporaryPathFor(script));
      const std::filesystem::path tmp = TemporaryPathFor(png);
      jobs[started] = std::make_unique<GnuplotJob>(png, tmp, script);
      if (!jobs[started]->Start(script_for(started, tmp), &errors[started])) jobs[started].reset();
      ++started;
    }
    if (jobs[i] != nullptr) {
      jobs[i]->Finish(&errors[i]);
      jobs[i].reset();
    }
  }
  return errors;
}

}  // namespace

bool RenderPlot(const PlotSpec& spec, const std::filesystem::path& png, std::string* error) {
  const std::vector<std::string> errors = RenderPlots({{&spec, png}}, 1);
  if (error != nullptr) *error = errors.front();
  return errors.front().empty();
}

std::vector<std::string> RenderPlots(
    const std::vector<std::pair<const PlotSpec*, std::filesystem::path>>& figures,
    int concurrency) {
  // Figures with nothing to plot are not drawn (their destinations stay as they were).
  std::vector<std::string> messages(figures.size());
  std::vector<std::filesystem::path> pngs;
  std::vector<size_t> index;  // of the figures drawn
  for (size_t i = 0; i < figures.size(); ++i) {
    if (figures[i].first->series.empty()) {
      messages[i] = "nothing to plot";
    } else {
      pngs.push_back(figures[i].second);
      index.push_back(i);
    }
  }
  const std::vector<std::string> errors = RunGnuplots(
      pngs,
      [&](size_t k, const std::filesystem::path& tmp) {
        return GnuplotScript(*figures[index[k]].first, tmp);
      },
      concurrency);
  for (size_t k = 0; k < index.size(); ++k) messages[index[k]] = errors[k];
  return messages;
}

bool RenderGridPlot(const GridPlotSpec& spec, const std::filesystem::path& png,
                    std::string* error) {
  std::vector<std::string> errors;
  if (GnuplotGridScript(spec, png).empty()) {
    errors = {"nothing to plot"};
  } else {
    errors = RunGnuplots(
        {png},
        [&](size_t, const std::filesystem::path& tmp) { return GnuplotGridScript(spec, tmp); }, 1);
  }
  if (error != nullptr) *error = errors.front();
  return errors.front().empty();
}

}  // namespace rfekit::io
