// The sections of `hca report` (app/report.hpp), in the order they are written: each report file's
// registration in turn. A new report file (its sections under its protocol's name) adds its
// registration here.
#include "app/report.hpp"

namespace hca::cli {

std::vector<ReportSection> report_sections() {
  std::vector<ReportSection> all;
  for (auto* registration : {uniaxial_report_sections, shear_fig4_report_sections, shear_fig5_report_sections,
                             shear_fig7_report_sections, shear_facts_report_sections})
    for (ReportSection& s : registration()) all.push_back(std::move(s));
  return all;
}

}  // namespace hca::cli
