// Rendering the report document as Markdown and as a self-contained HTML page.
#include "report/report_document.hpp"

#include <fmt/format.h>

#include <cctype>
#include <sstream>

namespace gnssguard::report {
namespace {

/// Markdown table cells may not hold '|' or line breaks.
std::string markdown_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

void markdown_table(std::ostringstream& md, const Table& table) {
  md << "**" << table.title << "**\n\n|";
  for (const auto& cell : table.header) md << " " << markdown_cell(cell) << " |";
  md << "\n|";
  for (std::size_t i = 0; i < table.header.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& row : table.rows) {
    md << "|";
    for (const auto& cell : row) md << " " << markdown_cell(cell) << " |";
    md << "\n";
  }
  md << "\n";
  for (const auto& note : table.notes) md << "- " << note << "\n";
  if (!table.notes.empty()) md << "\n";
}

std::string figure_links_markdown(const Figure& figure, bool with_png) {
  std::string links = fmt::format("[SVG]({0}.svg)", figure.name);
  if (with_png) links += fmt::format(" · [PNG]({}.png)", figure.name);
  return links +
         fmt::format(" · [data]({0}.dat) · [gnuplot script]({0}.gp) (redraw: `gnuplot {0}.gp`)", figure.name);
}

constexpr const char* kStyle = R"css(
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; max-width: 1100px; margin: 2em auto;
       padding: 0 1em; color: #222; line-height: 1.45; }
h1 { border-bottom: 2px solid #1f77b4; padding-bottom: .2em; }
h2 { border-bottom: 1px solid #ccc; padding-bottom: .15em; margin-top: 2em; }
.subtitle { color: #555; }
table { border-collapse: collapse; margin: .8em 0; font-size: .9em; }
caption { text-align: left; font-weight: bold; padding: .3em 0; }
th, td { border: 1px solid #ccc; padding: .25em .6em; text-align: left; vertical-align: top; }
th { background: #f0f4f8; }
tr:nth-child(even) td { background: #fafafa; }
td.number { text-align: right; font-variant-numeric: tabular-nums; }
.notes { font-size: .85em; color: #444; margin-top: 0; }
.missing { background: #fff4e5; border-left: 4px solid #ff9800; padding: .5em .8em; }
figure { margin: 1.2em 0; }
figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: .9em; color: #444; }
pre { background: #f6f8fa; padding: .6em; overflow-x: auto; font-size: .85em; }
)css";

bool looks_numeric(const std::string& text) {
  if (text.empty()) return false;
  for (char c : text) {
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == 'e'))
      return false;
  }
  return true;
}

void html_table(std::ostringstream& html, const Table& table) {
  html << "<table>\n<caption>" << escape_html(table.title) << "</caption>\n<thead><tr>";
  for (const auto& cell : table.header) html << "<th>" << escape_html(cell) << "</th>";
  html << "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.rows) {
    html << "<tr>";
    for (const auto& cell : row) {
      html << (looks_numeric(cell) ? "<td class=\"number\">" : "<td>") << escape_html(cell) << "</td>";
    }
    html << "</tr>\n";
  }
  html << "</tbody>\n</table>\n";
  if (!table.notes.empty()) {
    html << "<ul class=\"notes\">\n";
    for (const auto& note : table.notes) html << "<li>" << escape_html(note) << "</li>\n";
    html << "</ul>\n";
  }
}

void html_figure(std::ostringstream& html, const Figure& figure, bool with_png) {
  const std::string name = escape_html(figure.name);
  html << "<figure id=\"" << name << "\">\n<a href=\"" << name << ".svg\"><img src=\"" << name
       << ".svg\" alt=\"" << escape_html(figure.title) << "\"></a>\n<figcaption><b>"
       << escape_html(figure.title) << ".</b> " << escape_html(figure.caption) << " <a href=\"" << name
       << ".svg\">SVG</a>";
  if (with_png) html << " · <a href=\"" << name << ".png\">PNG</a>";
  html << " · <a href=\"" << name << ".dat\">data</a> · <a href=\"" << name
       << ".gp\">gnuplot script</a> (redraw: <code>gnuplot " << name
       << ".gp</code>)</figcaption>\n</figure>\n";
}

}  // namespace

std::vector<const Figure*> Document::figures() const {
  std::vector<const Figure*> all;
  for (const Section& section : sections) {
    for (const Figure& figure : section.figures) all.push_back(&figure);
  }
  return all;
}

std::string escape_html(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string render_markdown(const Document& document) {
  std::ostringstream md;
  md << "# " << document.title << "\n\n" << document.subtitle << "\n\n";
  for (const Section& section : document.sections) {
    md << "## " << section.title << "\n\n";
    for (const auto& note : section.missing) md << "> **Missing:** " << note << "\n\n";
    for (const auto& paragraph : section.paragraphs) md << paragraph << "\n\n";
    for (const Table& table : section.tables) markdown_table(md, table);
    for (const Figure& figure : section.figures) {
      md << "![" << figure.title << "](" << figure.name << ".svg)\n\n*" << figure.title << ".* "
         << figure.caption << " " << figure_links_markdown(figure, document.with_png) << "\n\n";
    }
    for (const CodeBlock& block : section.code_blocks) {
      md << "**" << block.title << "**\n\n```toml\n"
         << block.text << (block.text.ends_with('\n') ? "" : "\n") << "```\n\n";
    }
  }
  return md.str();
}

std::string render_html(const Document& document) {
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
       << escape_html(document.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>"
       << escape_html(document.title) << "</h1>\n<p class=\"subtitle\">" << escape_html(document.subtitle)
       << "</p>\n<nav><ul>\n";
  for (std::size_t i = 0; i < document.sections.size(); ++i) {
    html << "<li><a href=\"#section-" << i << "\">" << escape_html(document.sections[i].title)
         << "</a></li>\n";
  }
  html << "</ul></nav>\n";
  for (std::size_t i = 0; i < document.sections.size(); ++i) {
    const Section& section = document.sections[i];
    html << "<section id=\"section-" << i << "\">\n<h2>" << escape_html(section.title) << "</h2>\n";
    for (const auto& note : section.missing)
      html << "<p class=\"missing\"><b>Missing:</b> " << escape_html(note) << "</p>\n";
    for (const auto& paragraph : section.paragraphs) html << "<p>" << escape_html(paragraph) << "</p>\n";
    for (const Table& table : section.tables) html_table(html, table);
    for (const Figure& figure : section.figures) html_figure(html, figure, document.with_png);
    for (const CodeBlock& block : section.code_blocks) {
      html << "<h3>" << escape_html(block.title) << "</h3>\n<pre>" << escape_html(block.text) << "</pre>\n";
    }
    html << "</section>\n";
  }
  html << "</body>\n</html>\n";
  return html.str();
}

}  // namespace gnssguard::report
