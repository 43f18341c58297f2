// campaign.html: one self-contained page (inline CSS and SVG; no script, no network) with a
// campaign's distributions: per figure, one strip per fault set with every trial as a dot, the
// p5..p95 box, the median line and the mean mark; the aggregates' tables and one row per trial.
#pragma once

#include <string>

#include "cli/campaign_results.hpp"

namespace aerie::cli {

std::string campaign_html(const CampaignResults& results);

}  // namespace aerie::cli
