#pragma once
// The demo's report, twice: report.md for reading in a terminal or on a forge, index.html
// for a browser (self-contained: inline style, relative links to the videos and pictures).
// Both carry the same sections: settings, files, held-out sentences, fitting accuracy,
// training curve, the evaluate table with its baselines, the check against the mean pose,
// and the time of every stage.
#include <string>

#include "pipeline/demo.h"

namespace vkg::pipeline {

std::string report_markdown(const DemoSettings& settings, const DemoResult& result);
std::string index_html(const DemoSettings& settings, const DemoResult& result);

// The line both reports carry and the demo's test reads.
std::string mean_pose_verdict(const DemoResult& result);

}  // namespace vkg::pipeline
