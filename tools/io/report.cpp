#include "tools/io/report.h"

#include <cctype>
#include <fstream>
#include <iterator>
#include <sstream>

namespace rfekit::io {

std::string HtmlEscape(const std::string& text) {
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

std::string Base64Encode(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

namespace {

void RenderParagraphs(const std::string& text, std::ostringstream& html) {
  std::istringstream in(text);
  std::string line, paragraph;
  auto flush = [&] {
    if (!paragraph.empty()) html << "<p>" << HtmlEscape(paragraph) << "</p>\n";
    paragraph.clear();
  };
  while (std::getline(in, line)) {
    if (line.empty()) {
      flush();
    } else {
      if (!paragraph.empty()) paragraph += ' ';
      paragraph += line;
    }
  }
  flush();
}

}  // namespace

std::string RenderReportHtml(const Report& report) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
       << HtmlEscape(report.title) << "</title>\n<style>\n"
       << "body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222}\n"
          "h1{font-size:1.6em}h2{font-size:1.25em;border-bottom:1px solid #ccc;padding-top:.5em}\n"
          "table{border-collapse:collapse;margin:.5em 0 1em;display:block;overflow-x:auto;max-width:100%}"
          "td,th{border:1px solid #bbb;overflow-wrap:anywhere;"
          "padding:.25em .6em;text-align:left;font-variant-numeric:tabular-nums}"
          "th{background:#eee}caption{text-align:left;font-weight:bold;padding:.3em 0}\n"
          "figure{margin:1em 0}figcaption{font-size:.9em;color:#555}img{max-width:100%}\n"
          "pre{background:#f6f6f6;padding:.8em;overflow-x:auto;font-size:.85em}\n"
          ".warning{border:2px solid #b00;background:#fff0f0;padding:.6em 1em;margin:1em 0}"
          ".warning strong{color:#b00}\n"
          ".animation .panels{display:flex;gap:1em;flex-wrap:wrap}.animation .panel{flex:1 1 420px;"
          "margin:0}.animation svg{width:100%;height:320px;background:#f4f8fb;border:1px solid #ccd}"
          ".animation polyline{fill:none;stroke-linejoin:round;vector-effect:non-scaling-stroke}"
          ".animation .structure{stroke:#345;stroke-width:4}.animation .rope{stroke:#a60;"
          "stroke-width:1.5}.animation .ground{stroke:#3a7bd5;stroke-width:2}"
          ".animation .load{fill:#c33}.animation .controls{margin:.4em 0}"
          ".animation input[type=range]{width:60%;vertical-align:middle}\n"
       << "</style>\n</head>\n<body>\n<h1>" << HtmlEscape(report.title) << "</h1>\n";
  if (!report.subtitle.empty()) html << "<p><em>" << HtmlEscape(report.subtitle) << "</em></p>\n";
  if (!report.warnings.empty()) {
    html << "<div class=\"warning\" role=\"alert\"><strong>This result failed "
         << report.warnings.size() << (report.warnings.size() == 1 ? " check" : " checks")
         << "</strong>\n<ul>\n";
    for (const auto& w : report.warnings) html << "<li>" << HtmlEscape(w) << "</li>\n";
    html << "</ul></div>\n";
  }
  for (const auto& section : report.sections) {
    // An id from the title ("motion", "figures"): report.html#motion opens at the section.
    std::string id;
    for (const char c : section.title) {
      if (std::isalnum(static_cast<unsigned char>(c))) {
        id += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      } else if (!id.empty() && id.back() != '-') {
        id += '-';
      }
    }
    html << "<h2 id=\"" << HtmlEscape(id) << "\">" << HtmlEscape(section.title) << "</h2>\n";
    RenderParagraphs(section.text, html);
    if (!section.html.empty()) html << section.html;
    for (const auto& table : section.tables) {
      html << "<table>\n";
      if (!table.caption.empty()) html << "<caption>" << HtmlEscape(table.caption) << "</caption>\n";
      html << "<tr>";
      for (const auto& h : table.header) html << "<th>" << HtmlEscape(h) << "</th>";
      html << "</tr>\n";
      for (const auto& row : table.rows) {
        html << "<tr>";
        for (const auto& cell : row) html << "<td>" << HtmlEscape(cell) << "</td>";
        html << "</tr>\n";
      }
      html << "</table>\n";
    }
    for (const auto& figure : section.figures) {
      std::ifstream png(figure.png, std::ios::binary);
      html << "<figure>";
      if (png) {
        const std::string bytes((std::istreambuf_iterator<char>(png)),
                                std::istreambuf_iterator<char>());
        html << "<img alt=\"" << HtmlEscape(figure.caption) << "\" src=\"data:image/png;base64,"
             << Base64Encode(bytes) << "\">";
      } else {
        html << "<p>(figure not drawn: " << HtmlEscape(figure.png.filename().string())
             << " is missing; is gnuplot installed?)</p>";
      }
      html << "<figcaption>" << HtmlEscape(figure.caption) << "</figcaption></figure>\n";
    }
    if (!section.preformatted.empty()) {
      html << "<pre>" << HtmlEscape(section.preformatted) << "</pre>\n";
    }
  }
  html << "</body>\n</html>\n";
  return html.str();
}

}  // namespace rfekit::io
