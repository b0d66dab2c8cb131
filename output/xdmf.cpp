#include "xdmf.hpp"

#include <charconv>

namespace mps2d::xdmf {

void appendNumber(std::string& out, double v, int precision) {
  char buf[64];
  const auto r = precision > 0 ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision)
                               : std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip
  out.append(buf, r.ptr);
}

std::string xmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  }
  return o;
}

namespace {

// XDMF 3 as read by ParaView's three readers (legacy "XDMF Reader",
// Xdmf3ReaderS, Xdmf3ReaderT; tests/test_paraview.sh opens the file with each).
// The Xdmf3 readers need every DataItem typed (an item without NumberType is
// dropped: "Skipping unrecognized array type [None]") and a Polyvertex
// topology with its connectivity given (without it they make 0 cells, and the
// Points representation is blank). The connectivity is the snapshot's `id`
// dataset: the ids are a permutation of 0..N-1 (writeSnapshot checks), so it
// makes one vertex cell per particle without a dataset of its own.

/// One snapshot dataset as an XDMF node attribute (cols > 0: N x cols).
struct XdmfField {
  const char* name;
  const char* attribute_type;
  const char* number_type;
  int precision;
  int cols;
};

// The types of writeSnapshot's datasets. velocity is one 2-component Vector
// (the legacy reader pads it to 3 components, the Xdmf3 readers keep 2).
constexpr XdmfField kXdmfFields[] = {
    {"pressure", "Scalar", "Float", 8, 0},     {"velocity", "Vector", "Float", 8, 2},
    {"number_density", "Scalar", "Float", 8, 0}, {"kind", "Scalar", "Char", 1, 0},
    {"free_surface", "Scalar", "UChar", 1, 0},   {"id", "Scalar", "Int", 8, 0},
    {"group", "Scalar", "Int", 4, 0},
};

/// `<DataItem>` over the HDF5 dataset `path`, N (x cols) elements.
void appendHdfItem(std::string& x, const std::string& path, const std::string& n, int cols, const char* number_type,
                   int precision) {
  x += "<DataItem Dimensions=\"" + n + (cols > 0 ? " " + std::to_string(cols) : std::string()) + "\" NumberType=\"" +
       number_type + "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" + path + "</DataItem>";
}

}  // namespace


std::string xdmfText(const std::string& h5name, const std::vector<SnapshotInfo>& snaps) {
  std::string x;
  x.reserve(512 + snaps.size() * 2500);
  x += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
       "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
       "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
       "  <Domain>\n"
       "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& s : snaps) {
    const std::string n = std::to_string(s.n);
    const std::string base = h5name + ":/snapshots/" + s.name + "/";
    x += "      <Grid Name=\"snapshot_" + s.name + "\" GridType=\"Uniform\">\n        <Time Value=\"";
    appendNumber(x, s.time, 0);  // shortest round-trip form: reads back as the exact double
    x += "\"/>\n        <Information Name=\"step\" Value=\"" + std::to_string(s.step) + "\"/>\n";
    x += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\" NodesPerElement=\"1\">\n          ";
    appendHdfItem(x, base + "id", n, 0, "Int", 8);
    x += "\n        </Topology>\n        <Geometry GeometryType=\"XY\">\n          ";
    appendHdfItem(x, base + "position", n, 2, "Float", 8);
    x += "\n        </Geometry>\n";
    for (const XdmfField& f : kXdmfFields) {
      x += std::string("        <Attribute Name=\"") + f.name + "\" AttributeType=\"" + f.attribute_type +
           "\" Center=\"Node\">\n          ";
      appendHdfItem(x, base + f.name, n, f.cols, f.number_type, f.precision);
      x += "\n        </Attribute>\n";
    }
    x += "      </Grid>\n";
  }
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return x;
}

/// Throws unless p.id is a permutation of 0..N-1, which the XDMF topology
/// needs (Particles::add numbers particles so and reordering keeps it).

}  // namespace mps2d::xdmf
