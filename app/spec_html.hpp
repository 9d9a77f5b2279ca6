// The HTML pages of `mrca spec` (docs/spec.md, "HTML"): every markdown page of
// the package (README.md, blocks/*.md, whoever wrote them) rendered by
// cmark-gfm with its table extension, links between the pages turned from
// .md to .html, one shared stylesheet.
#pragma once

#include <filesystem>

namespace mrca::app::spec {

// Writes DIR/README.html, DIR/blocks/<page>.html for every DIR/blocks/*.md,
// DIR/style.css, and points DIR/index.html's links to the .md pages at
// their .html (and at the stylesheet). Throws UsageError when a file
// cannot be written.
void write_html(const std::filesystem::path& out);

}  // namespace mrca::app::spec
