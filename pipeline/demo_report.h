#pragma once
// The demo's report, twice: report.md for reading in a terminal or on a forge, index.html
// for a browser (self-contained: inline style, relative links to the videos and pictures).
// Both carry the same sections: settings, files, held-out sentences, fitting accuracy,
// training curve, the evaluate tables with their baselines, the verdict lines (lively, in
// sync, accurate, face, smooth: metrics/verdict.h) and the time of every stage.
#include <string>

#include "pipeline/demo.h"

namespace vkg::pipeline {

std::string report_markdown(const DemoSettings& settings, const DemoResult& result);
std::string index_html(const DemoSettings& settings, const DemoResult& result);

// The verdict's summary line ("3 of 5 pass; failing: ...") both reports and the demo print.
std::string verdict_line(const DemoResult& result);

}  // namespace vkg::pipeline
