// The XDMF 3 index of the snapshot files (see xdmf.hpp): plain text, one temporal collection of
// spatial collections, every array a Format="HDF" DataItem "FILE:/group/dataset".
#include "app/output/xdmf.hpp"

#include <fmt/format.h>

#include <fstream>

#include "app/output/results_file.hpp"

namespace fz::coupling {

namespace fs = std::filesystem;

namespace {

// One DataItem: `dims` as XDMF writes them ("N 3"), real (Float 8) or integer (Int 8).
std::string item(const std::string& dims, bool real, const std::string& path) {
  return fmt::format(
      "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"8\" Format=\"HDF\">{}</DataItem>",
      dims, real ? "Float" : "Int", path);
}

std::string attribute(const std::string& name, const char* type, const char* center,
                      const std::string& data) {
  return fmt::format(
      "        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n          {}\n"
      "        </Attribute>\n",
      name, type, center, data);
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::string xdmf_text(const std::vector<SnapshotEntry>& entries, const std::string& prefix) {
  std::string x;
  x += "<?xml version=\"1.0\" ?>\n";
  x += "<!-- feedzone snapshots: pellets and walls over time (docs/results.md) -->\n";
  x += "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n";
  x += "  <Domain>\n";
  x += "    <Grid Name=\"feedzone\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries) {
    const std::string h5 = escape(prefix + e.file);
    const std::string n = std::to_string(e.pellets);
    x += fmt::format(
        "    <Grid Name=\"snapshot_{:06d}\" GridType=\"Collection\" CollectionType=\"Spatial\">\n",
        e.index);
    x += fmt::format("      <Time Value=\"{:.17g}\"/>\n", e.time_s);
    // A grid of no elements is left out: the readers refuse an empty topology.
    if (e.pellets > 0) {
      x += "      <Grid Name=\"pellets\" GridType=\"Uniform\">\n";
      x += fmt::format(
          "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
          "NodesPerElement=\"1\"/>\n",
          n);
      x += fmt::format(
          "        <Geometry GeometryType=\"XYZ\">\n          {}\n        </Geometry>\n",
          item(n + " 3", true, h5 + ":/pellets/position"));
      x += attribute("Radius", "Scalar", "Node", item(n, true, h5 + ":/pellets/radius"));
      x += attribute("Velocity", "Vector", "Node", item(n + " 3", true, h5 + ":/pellets/velocity"));
      x += attribute("AngularVelocity", "Vector", "Node",
                     item(n + " 3", true, h5 + ":/pellets/angular_velocity"));
      x += attribute("Id", "Scalar", "Node", item(n, false, h5 + ":/pellets/id"));
      if (e.coordination)
        x += attribute("Coordination", "Scalar", "Node",
                       item(n, true, h5 + ":/pellets/coordination"));
      x += "      </Grid>\n";
    }
    if (e.wall_cells > 0) {
      const std::string nc = std::to_string(e.wall_cells);
      const std::string np = std::to_string(e.wall_points);
      x += "      <Grid Name=\"walls\" GridType=\"Uniform\">\n";
      x += fmt::format(
          "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">\n          {}\n"
          "        </Topology>\n",
          nc, item(nc + " 3", false, h5 + ":/walls/cells"));
      x += fmt::format(
          "        <Geometry GeometryType=\"XYZ\">\n          {}\n        </Geometry>\n",
          item(np + " 3", true, h5 + ":/walls/points"));
      x += attribute("Wall", "Scalar", "Cell", item(nc, false, h5 + ":/walls/wall"));
      x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
  }
  x += "    </Grid>\n";
  x += "  </Domain>\n";
  x += "</Xdmf>\n";
  return x;
}

void write_xdmf(const fs::path& xmf_file, const std::vector<SnapshotEntry>& entries,
                const fs::path& run_folder) {
  std::string prefix;
  if (!run_folder.empty()) {
    const fs::path from = fs::absolute(xmf_file).parent_path().lexically_normal();
    const fs::path rel = fs::absolute(run_folder).lexically_normal().lexically_relative(from);
    if (!rel.empty() && rel != ".") prefix = rel.generic_string() + "/";
  }
  fs::path tmp = xmf_file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << xdmf_text(entries, prefix);
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw ResultsError(fmt::format("{}: cannot write {}", xmf_file.string(), tmp.string()));
    }
  }
  commit_file(tmp, xmf_file);
}

}  // namespace fz::coupling
