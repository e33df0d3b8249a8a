// report.h5: its summary attributes and the figure names, then the provenance.
#include "schema/report_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/hdf5_writer.hpp"
#include "io/provenance_attributes.hpp"

namespace gnssguard {

using namespace report_file;  // this file is the schema: its paths read unqualified

void write_report_file(const std::filesystem::path& output, const ReportFileContent& content,
                       const Provenance& provenance) {
  Hdf5Writer writer(output);
  write_provenance(writer, provenance);
  writer.create_group(kSummary);
  writer.set_attribute(kSummary, "figures", static_cast<std::int64_t>(content.figure_names.size()));
  writer.set_attribute(kSummary, "missing_inputs",
                       content.missing_inputs.empty()
                           ? std::string("none")
                           : fmt::format("{}", fmt::join(content.missing_inputs, ", ")));
  if (!content.figure_names.empty()) writer.write(kFigureNames, content.figure_names, DatasetAttributes{});
  writer.commit();
}

}  // namespace gnssguard
