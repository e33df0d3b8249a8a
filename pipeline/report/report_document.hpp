// The report as a document of sections (text, tables, figures, preformatted blocks), rendered as
// Markdown (report.md) and as one self-contained HTML page (index.html, inline CSS).
#pragma once

#include <string>
#include <vector>

#include "report/gnuplot_figure.hpp"
#include "report/report_tables.hpp"

namespace gnssguard::report {

struct CodeBlock {
  std::string title;
  std::string text;
};

struct Section {
  std::string title;
  std::vector<std::string> paragraphs;  ///< plain text (escaped for HTML)
  std::vector<std::string> missing;     ///< "what is missing" notes, shown highlighted
  std::vector<Table> tables;
  std::vector<Figure> figures;  ///< drawn as name.svg / name.png beside the page
  std::vector<CodeBlock> code_blocks;
};

struct Document {
  std::string title;
  std::string subtitle;
  std::vector<Section> sections;
  bool with_png = true;  ///< link each figure's PNG too

  std::vector<const Figure*> figures() const;
};

/// Markdown: tables as pipe tables, figures as ![caption](name.svg) with links to .png, .dat, .gp.
std::string render_markdown(const Document& document);

/// HTML5 page with inline CSS; figures as <img src="name.svg">, tables as <table>.
std::string render_html(const Document& document);

/// Escapes &, <, >, " for HTML text and attributes.
std::string escape_html(const std::string& text);

}  // namespace gnssguard::report
