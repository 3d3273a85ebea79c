#pragma once
// report.html: one self-contained page (figures embedded as base64 PNG data URIs) with the
// numbers, the model's parameters and the provenance of a study.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rfekit::io {

struct ReportTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct ReportFigure {
  std::string caption;
  std::filesystem::path png;  // embedded when it exists; otherwise the caption says it is missing
};

struct ReportSection {
  std::string title;
  std::string text;  // plain text paragraphs (escaped; blank lines separate paragraphs)
  std::vector<ReportTable> tables;
  std::vector<ReportFigure> figures;
  std::string preformatted;  // shown verbatim in a <pre> block when non-empty (e.g. the model file)
};

struct Report {
  std::string title;
  std::string subtitle;
  // Shown first, in a box that cannot be missed: the checks the result failed (exit code 3).
  std::vector<std::string> warnings;
  std::vector<ReportSection> sections;
};

// The page as HTML text.
std::string RenderReportHtml(const Report& report);

// HTML-escapes &, <, >, " and '.
std::string HtmlEscape(const std::string& text);

// Standard base64 (RFC 4648) of `bytes`.
std::string Base64Encode(const std::string& bytes);

}  // namespace rfekit::io
