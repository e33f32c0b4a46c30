// hullopt hull …: import, inspect, export, plot and generate hulls.
#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "hullopt/app/commands.hpp"
#include "hullopt/app/hull_io.hpp"
#include "hullopt/app/svg.hpp"
#include "hullopt/iges/iges.hpp"
#include "hullopt/nurbs/generate.hpp"
#include "hullopt/nurbs/tessellate.hpp"

namespace hullopt::app {
namespace {

void print_info(const LoadedHull& loaded, const nurbs::Hydrostatics& h, const std::string& file) {
  std::printf("%s: %d patches (%d trimmed), read in %s\n", file.c_str(), h.patches, loaded.trimmed_faces,
              loaded.unit_name.c_str());
  for (const auto& line : loaded.report.lines) std::printf("  %s\n", line.c_str());
  std::printf("Lpp %.4f m   B %.4f m   T %.4f m   Lpp/B %.3f   B/T %.3f\n", h.lpp, h.beam, h.draft, h.lpp / h.beam,
              h.beam / h.draft);
  std::printf("volume %.5f m3   wetted surface S0 %.4f m2   LCB %.4f Lpp from FP (%+.2f %% Lpp fwd of midship)\n",
              h.volume, h.wetted_surface, h.lcb / h.lpp, 100.0 * (0.5 - h.lcb / h.lpp));
  std::printf("Cb %.4f   Cm %.4f   Cp %.4f   Cwp %.4f   Cp aft %.4f   Cp fwd %.4f   Cwp aft %.4f   Cwp fwd %.4f\n", h.cb,
              h.cm, h.cp, h.cwp, h.cp_aft, h.cp_fwd, h.cwp_aft, h.cwp_fwd);
  std::printf("parallel middle body x/Lpp %.4f to %.4f (Lp fwd %.4f, aft %.4f of the half length)\n", h.pmb_x_fwd / h.lpp,
              h.pmb_x_aft / h.lpp, h.pmb_fraction_fwd, h.pmb_fraction_aft);
}

// Both sides as one triangle mesh (the port half mirrored with its winding reversed).
std::unique_ptr<aiScene> make_scene(const nurbs::HullSurface& hull, double tolerance) {
  nurbs::Mesh mesh;
  for (size_t i = 0; i < hull.patches.size(); ++i) nurbs::tessellate(hull.patches[i], tolerance, mesh, static_cast<int>(i));
  const int sides = hull.half_body ? 2 : 1;
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode();
  scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene->mNumMaterials = 1;
  scene->mMeshes = new aiMesh*[1]{new aiMesh()};
  scene->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mRootNode->mNumMeshes = 1;
  aiMesh* m = scene->mMeshes[0];
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  const auto nv = static_cast<unsigned>(mesh.vertices.size());
  m->mNumVertices = nv * static_cast<unsigned>(sides);
  m->mVertices = new aiVector3D[m->mNumVertices];
  m->mNormals = new aiVector3D[m->mNumVertices];
  for (int side = 0; side < sides; ++side)
    for (unsigned i = 0; i < nv; ++i) {
      const double s = side == 0 ? 1.0 : -1.0;
      const auto& p = mesh.vertices[i];
      const auto& n = mesh.normals[i];
      m->mVertices[static_cast<unsigned>(side) * nv + i] = aiVector3D(static_cast<float>(p.x()), static_cast<float>(s * p.y()), static_cast<float>(p.z()));
      m->mNormals[static_cast<unsigned>(side) * nv + i] = aiVector3D(static_cast<float>(n.x()), static_cast<float>(s * n.y()), static_cast<float>(n.z()));
    }
  const auto nt = static_cast<unsigned>(mesh.triangles.size());
  m->mNumFaces = nt * static_cast<unsigned>(sides);
  m->mFaces = new aiFace[m->mNumFaces];
  for (int side = 0; side < sides; ++side)
    for (unsigned t = 0; t < nt; ++t) {
      aiFace& f = m->mFaces[static_cast<unsigned>(side) * nt + t];
      f.mNumIndices = 3;
      f.mIndices = new unsigned[3];
      const auto& tri = mesh.triangles[t];
      const unsigned off = static_cast<unsigned>(side) * nv;
      f.mIndices[0] = off + static_cast<unsigned>(tri[0]);
      f.mIndices[1] = off + static_cast<unsigned>(side == 0 ? tri[1] : tri[2]);
      f.mIndices[2] = off + static_cast<unsigned>(side == 0 ? tri[2] : tri[1]);
    }
  return scene;
}

void export_hull(const nurbs::HullSurface& hull, const std::filesystem::path& out, double tolerance, const std::string& unit) {
  const std::string ext = out.extension().string();
  if (ext == ".igs" || ext == ".iges") {
    iges::WriteOptions w;
    w.unit = unit == "mm" ? iges::Unit::millimetre : iges::Unit::metre;
    w.description = "hullopt ship-frame lpp=" + std::to_string(hull.lpp) + " draft=" + std::to_string(hull.draft);
    try {
      iges::write_iges(out, hull.patches, w);
    } catch (const iges::Error& e) {
      throw UserError(e.what());
    }
    return;
  }
  const char* format = ext == ".stl" ? "stlb" : ext == ".obj" ? "obj" : ext == ".ply" ? "plyb" : ext == ".glb" ? "glb2" : nullptr;
  if (!format) throw UserError(out.string() + ": unknown output format; use .igs, .stl, .obj, .ply or .glb");
  const auto scene = make_scene(hull, tolerance);
  Assimp::Exporter exporter;
  const auto tmp = std::filesystem::path(out.string() + ".tmp" + ext);
  if (exporter.Export(scene.get(), format, tmp.string()) != AI_SUCCESS) {
    std::filesystem::remove(tmp);
    throw UserError(out.string() + ": mesh export failed: " + exporter.GetErrorString());
  }
  std::filesystem::rename(tmp, out);
}

}  // namespace

void add_hull_commands(CLI::App& app) {
  auto* hull = app.add_subcommand("hull", "Import, inspect, export, plot and generate hulls");
  hull->require_subcommand(1);

  {  // info
    auto* cmd = hull->add_subcommand("info", "Detected frame and hydrostatics of a hull file");
    auto file = std::make_shared<std::string>();
    auto opts = std::make_shared<HullOptions>();
    auto json = std::make_shared<bool>(false);
    cmd->add_option("FILE", *file, "IGES hull file")->required();
    add_hull_options(*cmd, *opts);
    cmd->add_flag("--json", *json, "Print one JSON object (SI units, lcb as x/Lpp from FP)");
    cmd->callback([=] {
      const LoadedHull loaded = load_hull(*file, *opts);
      const nurbs::Hydrostatics h = nurbs::hydrostatics(loaded.hull);
      if (*json) {
        nlohmann::json j = hydrostatics_json(h);
        j["file"] = *file;
        j["half_body"] = loaded.hull.half_body;
        j["trimmed_faces"] = loaded.trimmed_faces;
        j["frame"] = loaded.report.lines;
        std::cout << j.dump(2) << '\n';
      } else {
        print_info(loaded, h, *file);
      }
    });
  }
  {  // export
    auto* cmd = hull->add_subcommand("export", "Write a hull as IGES (ship frame) or as a mesh (STL, OBJ, PLY, GLB)");
    auto file = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto opts = std::make_shared<HullOptions>();
    auto tol = std::make_shared<double>(1e-4);
    auto unit = std::make_shared<std::string>("m");
    cmd->add_option("FILE", *file, "IGES hull file")->required();
    cmd->add_option("-o,--output", *out, "Output file: .igs, .stl, .obj, .ply or .glb")->required();
    cmd->add_option("--tolerance", *tol, "Chordal tolerance of the mesh (m)")->check(CLI::PositiveNumber);
    cmd->add_option("--out-unit", *unit, "Unit of an IGES output: m or mm")->check(CLI::IsMember({"m", "mm"}));
    add_hull_options(*cmd, *opts);
    cmd->callback([=] {
      const LoadedHull loaded = load_hull(*file, *opts);
      export_hull(loaded.hull, *out, *tol, *unit);
      std::printf("wrote %s\n", out->c_str());
    });
  }
  {  // plot
    auto* cmd = hull->add_subcommand("plot", "Body plan (S.0–S.10) and sectional-area curve as SVG");
    auto file = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto opts = std::make_shared<HullOptions>();
    cmd->add_option("FILE", *file, "IGES hull file")->required();
    cmd->add_option("-o,--output", *out, "Output SVG file")->required();
    add_hull_options(*cmd, *opts);
    cmd->callback([=] {
      const LoadedHull loaded = load_hull(*file, *opts);
      HullDrawing d;
      d.hull = &loaded.hull;
      d.hydrostatics = nurbs::hydrostatics(loaded.hull);
      d.label = loaded.hull.name;
      write_bodyplan_svg(*out, {d});
      std::printf("wrote %s\n", out->c_str());
    });
  }
  {  // compare
    auto* cmd = hull->add_subcommand("compare", "Body plans and sectional-area curves of several hulls overlaid (SVG)");
    auto files = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>();
    auto opts = std::make_shared<HullOptions>();
    cmd->add_option("FILES", *files, "Two or more IGES hull files")->required()->expected(2, 16);
    cmd->add_option("-o,--output", *out, "Output SVG file")->required();
    add_hull_options(*cmd, *opts);
    cmd->callback([=] {
      static const char* colours[] = {"#1f4e79", "#c0392b", "#27ae60", "#8e44ad", "#d35400", "#16a085"};
      std::vector<LoadedHull> loaded;
      loaded.reserve(files->size());
      for (const auto& f : *files) loaded.push_back(load_hull(f, *opts));
      std::vector<HullDrawing> drawings;
      for (size_t k = 0; k < loaded.size(); ++k) {
        HullDrawing d;
        d.hull = &loaded[k].hull;
        d.hydrostatics = nurbs::hydrostatics(loaded[k].hull);
        d.label = loaded[k].hull.name;
        d.colour = colours[k % 6];
        drawings.push_back(d);
      }
      write_bodyplan_svg(*out, drawings);
      std::printf("wrote %s\n", out->c_str());
    });
  }
  {  // generate
    auto* cmd = hull->add_subcommand("generate", "Build a parametric VLCC-type tanker parent hull (IGES, ship frame)");
    auto p = std::make_shared<nurbs::TankerParameters>();
    auto stern = std::make_shared<std::string>("V");
    auto out = std::make_shared<std::string>();
    cmd->add_option("--stern", *stern, "After-body frame shape: V, U or a number in [0, 1] (0 = V, 1 = U)");
    cmd->add_option("--lpp", p->lpp, "Length between perpendiculars (m)")->check(CLI::PositiveNumber);
    cmd->add_option("--lpp-over-beam", p->lpp_over_beam, "Lpp/B");
    cmd->add_option("--beam-over-draft", p->beam_over_draft, "B/T");
    cmd->add_option("--pmb-fwd", p->pmb_fwd, "Fore end of the parallel middle body, x/Lpp from FP");
    cmd->add_option("--pmb-aft", p->pmb_aft, "Aft end of the parallel middle body, x/Lpp from FP");
    cmd->add_option("--bulb-length", p->bulb_length, "Bulb nose ahead of the FP, x/Lpp");
    cmd->add_option("--propeller-diameter", p->propeller_diameter, "Propeller diameter / Lpp");
    cmd->add_option("-o,--output", *out, "Output IGES file")->required();
    cmd->callback([=] {
      if (*stern == "V" || *stern == "v") {
        p->stern = 0.0;
      } else if (*stern == "U" || *stern == "u") {
        p->stern = 1.0;
      } else {
        try {
          size_t used = 0;
          p->stern = std::stod(*stern, &used);
          if (used != stern->size()) throw std::invalid_argument("trailing characters");
        } catch (const std::exception&) {
          throw UserError("--stern '" + *stern + "': give V, U or a number in [0, 1]");
        }
      }
      nurbs::HullSurface h;
      try {
        h = nurbs::generate_tanker(*p);
      } catch (const std::invalid_argument& e) {
        throw UserError(e.what());
      }
      export_hull(h, *out, 1e-4, "m");
      const auto hs = nurbs::hydrostatics(h);
      std::printf("wrote %s: Lpp %.4f m, B %.4f m, T %.4f m, volume %.5f m3, Cb %.4f, Cp aft %.4f\n", out->c_str(), hs.lpp,
                  hs.beam, hs.draft, hs.volume, hs.cb, hs.cp_aft);
    });
  }
}

}  // namespace hullopt::app
