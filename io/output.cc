/**
 * @file io/output.cc
 * @brief ParaView output (see output.h).
 */
#include "io/output.h"

#include "materials/tensor.h"

#include <Eigen/Eigenvalues>


#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUtilities.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace io {

namespace fs = std::filesystem;

void write_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << content;
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw OutputError("cannot write " + tmp);
    }
  }
  commit_file(tmp, path);
}

namespace {

/// fsync the file or directory `path`: 0, or the errno of a flush that lost data (EIO, ENOSPC,
/// EDQUOT). A file that cannot be opened again, or a file system that does not flush (EINVAL,
/// ENOSYS, EROFS), is not an error: the rename still makes the write atomic.
int flush_to_disk(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return 0;
  const int error = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return error == EIO || error == ENOSPC || error == EDQUOT ? error : 0;
}

} // namespace

void commit_file(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  if (const int error = flush_to_disk(tmp, O_RDONLY))
    ec = std::error_code(error, std::generic_category());
  if (!ec) fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw OutputError("cannot write " + path + " (" + ec.message() + ")");
  }
  // the rename itself: best effort (some file systems refuse to fsync a directory)
  const fs::path folder = fs::path(path).parent_path();
  flush_to_disk(folder.empty() ? std::string(".") : folder.string(), O_RDONLY | O_DIRECTORY);
}

void make_run_directory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "frames", ec);
  if (ec)
    throw std::runtime_error("run directory " + dir + " (--output or Output/Directory): " +
                             ec.message());
}

std::size_t clear_earlier_run(const std::string& dir) {
  std::error_code ec;
  // the names a run writes (a restart's carry _restart_<step> or _r<step>), and their .tmp files
  static const std::regex top(
      R"((summary\.json|checkpoint\.h5|conversions\.csv|history(_restart_\d+)?\.csv|)"
      R"(parameters(_restart_\d+)?\.prm|[\w.-]+\.pvd)(\.tmp)?)");
  static const std::regex frames(R"((particles|mesh)(_r\d+)?_\d+\.(vtp|vtu)(\.tmp)?)");
  std::size_t removed = 0;
  auto sweep = [&](const fs::path& folder, const std::regex& names) {
    std::vector<fs::path> old; // (listed first: not removed while the listing runs)
    for (const auto& entry : fs::directory_iterator(folder, ec))
      if (entry.is_regular_file(ec) && std::regex_match(entry.path().filename().string(), names))
        old.push_back(entry.path());
    for (const auto& path : old) {
      if (!fs::remove(path, ec) || ec)
        throw std::runtime_error("run directory " + dir + ": cannot remove " + path.string() +
                                 " of an earlier run: " + ec.message());
      ++removed;
    }
  };
  sweep(fs::path(dir), top);
  sweep(fs::path(dir) / "frames", frames);
  return removed;
}

void write_parameters(const std::string& dir, const std::string& prm, long step) {
  if (prm.empty()) return;
  const std::string name =
      step == 0 ? "parameters.prm" : "parameters_restart_" + std::to_string(step) + ".prm";
  write_atomically((fs::path(dir) / name).string(), prm);
}

FrameWriter::FrameWriter(std::string dir, std::string basename, std::string prefix)
    : dir_(std::move(dir)), basename_(std::move(basename)), prefix_(std::move(prefix)) {
  fs::create_directories(fs::path(dir_) / "frames");
}

namespace {

vtkNew<vtkDoubleArray> scalar_array(const char* name, std::size_t n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(vtkIdType(n));
  return a;
}

} // namespace

template <int dim>
void FrameWriter::write(const sph::ParticleSystem<dim>& system, double time, long step) {
  const auto& p = system.particles();
  const std::size_t n = system.n_real();

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(n));
  vtkNew<vtkCellArray> verts;
  for (std::size_t i = 0; i < n; ++i) {
    double xyz[3] = {0, 0, 0};
    for (int d = 0; d < dim; ++d) xyz[d] = p.x[i][d];
    points->SetPoint(vtkIdType(i), xyz);
    const vtkIdType id = vtkIdType(i);
    verts->InsertNextCell(1, &id);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);

  auto rho = scalar_array("density_kg_per_m3", n);
  auto pres = scalar_array("pressure_Pa", n);
  auto vm = scalar_array("von_mises_Pa", n);
  auto eps = scalar_array("plastic_strain", n);
  auto e = scalar_array("internal_energy_J_per_kg", n);
  auto h = scalar_array("smoothing_length_m", n);
  auto temp = scalar_array("temperature_K", n);
  vtkNew<vtkDoubleArray> vel;
  vel->SetName("velocity_m_per_s");
  vel->SetNumberOfComponents(3);
  vel->SetNumberOfTuples(vtkIdType(n));
  vtkNew<vtkDoubleArray> dev;
  dev->SetName("deviatoric_stress_Pa");
  dev->SetNumberOfComponents(9);
  dev->SetNumberOfTuples(vtkIdType(n));
  vtkNew<vtkIntArray> mat;
  mat->SetName("material");
  mat->SetNumberOfTuples(vtkIdType(n));
  vtkNew<vtkIntArray> origin;
  origin->SetName("origin_element");
  origin->SetNumberOfTuples(vtkIdType(n));
  vtkNew<vtkDoubleArray> born;
  born->SetName("converted_at_s");
  born->SetNumberOfTuples(vtkIdType(n));

  for (std::size_t i = 0; i < n; ++i) {
    const vtkIdType k = vtkIdType(i);
    rho->SetValue(k, p.rho[i]);
    pres->SetValue(k, p.p[i]);
    vm->SetValue(k, materials::von_mises(p.s[i]));
    eps->SetValue(k, p.eps_p[i]);
    e->SetValue(k, p.e[i]);
    h->SetValue(k, p.h[i]);
    temp->SetValue(k, p.T[i]);
    double vv[3] = {0, 0, 0};
    for (int d = 0; d < dim; ++d) vv[d] = p.v[i][d];
    vel->SetTuple(k, vv);
    double ss[9];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) ss[3 * a + b] = p.s[i](a, b);
    dev->SetTuple(k, ss);
    mat->SetValue(k, p.material[i]);
    origin->SetValue(k, p.origin[i]);
    born->SetValue(k, p.born[i]);
  }
  auto* pd = poly->GetPointData();
  if (!p.H.empty()) {
    // the smoothing tensor, 3x3 (in 2D padded with the smallest in-plane axis, so that ParaView's
    // Tensor Glyph draws a flat ellipsoid), and its eigenvalues, smallest first
    vtkNew<vtkDoubleArray> tensor, eig;
    tensor->SetName("H_tensor_m");
    tensor->SetNumberOfComponents(9);
    tensor->SetNumberOfTuples(vtkIdType(n));
    eig->SetName("H_eigenvalues_m");
    eig->SetNumberOfComponents(3);
    eig->SetNumberOfTuples(vtkIdType(n));
    for (std::size_t i = 0; i < n; ++i) {
      Eigen::SelfAdjointEigenSolver<sph::MatD<dim>> es;
      es.computeDirect(p.H[i]);
      double t[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, l[3] = {0, 0, 0};
      for (int a = 0; a < dim; ++a) {
        l[a] = es.eigenvalues()[a];
        for (int b = 0; b < dim; ++b) t[3 * a + b] = p.H[i](a, b);
      }
      for (int a = dim; a < 3; ++a) t[3 * a + a] = l[a] = es.eigenvalues()[0];
      tensor->SetTuple(vtkIdType(i), t);
      eig->SetTuple(vtkIdType(i), l);
    }
    pd->AddArray(tensor);
    pd->AddArray(eig);
  }
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(rho), static_cast<vtkDataArray*>(pres),
                          static_cast<vtkDataArray*>(vel), static_cast<vtkDataArray*>(dev),
                          static_cast<vtkDataArray*>(vm), static_cast<vtkDataArray*>(eps),
                          static_cast<vtkDataArray*>(e), static_cast<vtkDataArray*>(h),
                          static_cast<vtkDataArray*>(temp), static_cast<vtkDataArray*>(mat),
                          static_cast<vtkDataArray*>(origin), static_cast<vtkDataArray*>(born)})
    pd->AddArray(a);

  std::ostringstream name;
  name << "frames/" << prefix_ << "_" << std::setw(6) << std::setfill('0') << frames_ << ".vtp";
  const fs::path final_path = fs::path(dir_) / name.str();
  const std::string tmp = final_path.string() + ".tmp";
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(tmp.c_str());
  writer->SetInputData(poly);
  writer->SetDataModeToBinary();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw OutputError("VTK could not write " + tmp);
  }
  commit_file(tmp, final_path.string());
  (void)step;

  records_.push_back({time, name.str(), 0});
  ++frames_;
  write_series();
}

void FrameWriter::add_part(double time, const std::string& file, int part) {
  records_.push_back({time, file, part});
  write_series();
}

void FrameWriter::write_series() const {
  // <VTKFile type="Collection"><Collection><DataSet timestep part file/>...
  vtkNew<vtkXMLDataElement> root, collection;
  root->SetName("VTKFile");
  root->SetAttribute("type", "Collection");
  root->SetAttribute("version", "0.1");
  root->SetAttribute("byte_order", "LittleEndian");
  collection->SetName("Collection");
  for (const auto& r : records_) {
    vtkNew<vtkXMLDataElement> set;
    set->SetName("DataSet");
    std::ostringstream time;
    time << std::setprecision(17) << r.time;
    set->SetAttribute("timestep", time.str().c_str());
    set->SetAttribute("group", "");
    set->SetIntAttribute("part", r.part);
    set->SetAttribute("file", r.file.c_str());
    collection->AddNestedElement(set);
  }
  root->AddNestedElement(collection);
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n";
  vtkIndent indent;
  vtkXMLUtilities::FlattenElement(root, out, &indent);
  out << "\n";
  write_atomically((fs::path(dir_) / (basename_ + ".pvd")).string(), out.str());
}

template void FrameWriter::write<1>(const sph::ParticleSystem<1>&, double, long);
template void FrameWriter::write<2>(const sph::ParticleSystem<2>&, double, long);
template void FrameWriter::write<3>(const sph::ParticleSystem<3>&, double, long);

} // namespace io
