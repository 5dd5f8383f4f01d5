// The reference FEM against an independent FEM code: the cantilever of fem_cantilever.hpp written as a CalculiX
// deck (C3D20 elements, the same nodes, clamped nodes and consistent nodal loads), solved by `ccx`, compared node
// by node. Skipped when ccx is not installed (Debian package calculix-ccx).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <fmt/format.h>

#include "fem/fem_cantilever.hpp"
#include "framesim/pipeline/precompute.hpp"

namespace framesim {
namespace {

bool have_ccx() {
  return std::system("command -v ccx > /dev/null 2>&1") == 0;
}

TEST(FemCalculix, CantileverAgreesWithCalculixC3D20) {
  if (!have_ccx())
    GTEST_SKIP() << "ccx (CalculiX) is not installed";
  for (const double nu : {0.0, 0.3}) {
    nlohmann::json doc = testing::cantilever_scene(0.1, nu);
    doc["model"] = {{"kind", "fem"}, {"subdivision", 1}, {"gauss_points", 3}};
    const scenefile::Scene scene = scenefile::parse_scene(doc.dump(), "fem_calculix.json");
    const model::Precomputation pre = pipeline::precompute(scene, /*frames=*/false);
    simulation::Simulation sim(scene, pre);
    const Eigen::VectorXd rest = sim.q();
    // Nodal loads: −∂(load potential)/∂x at rest (the loads are linear, so this is the load vector).
    const Eigen::VectorXd f = -(sim.total_energy().gradient(rest) - sim.elastic().gradient(rest));
    ASSERT_TRUE(sim.step().ok());
    const fem::HexMesh& mesh = *sim.model().hex_mesh();

    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / fmt::format("framesim_ccx_{}_{}", ::getpid(), nu == 0.0 ? 0 : 3);
    std::filesystem::create_directories(dir);
    {
      std::ofstream inp(dir / "beam.inp");
      inp << "*NODE\n";
      for (std::size_t a = 0; a < mesh.nodes.size(); ++a)
        inp << fmt::format("{}, {:.17g}, {:.17g}, {:.17g}\n", a + 1, mesh.nodes[a].x(), mesh.nodes[a].y(),
                           mesh.nodes[a].z());
      inp << fmt::format("*NSET, NSET=NALL, GENERATE\n1, {}, 1\n", mesh.nodes.size());
      inp << "*ELEMENT, TYPE=C3D20, ELSET=EALL\n";
      for (std::size_t e = 0; e < mesh.elements.size(); ++e) {
        inp << e + 1;
        for (int k = 0; k < 20; ++k)
          inp << (k == 15 ? ",\n" : ", ") << mesh.elements[e][static_cast<std::size_t>(k)] + 1;
        inp << '\n';
      }
      inp << "*BOUNDARY\n";
      for (std::size_t a = 0; a < mesh.nodes.size(); ++a)
        if (sim.fixed_dofs()[3 * a] != 0)
          inp << fmt::format("{}, 1, 3\n", a + 1);
      inp << fmt::format("*MATERIAL, NAME=M\n*ELASTIC\n{:.17g}, {:.17g}\n", testing::CANTILEVER_E, nu);
      inp << "*SOLID SECTION, ELSET=EALL, MATERIAL=M\n*STEP\n*STATIC\n*CLOAD\n";
      for (Eigen::Index i = 0; i < f.size(); ++i)
        if (f[i] != 0.0)
          inp << fmt::format("{}, {}, {:.17g}\n", i / 3 + 1, i % 3 + 1, f[i]);
      inp << "*NODE PRINT, NSET=NALL\nU\n*END STEP\n";
    }
    const std::string cmd = fmt::format("cd '{}' && ccx -i beam > ccx.log 2>&1", dir.string());
    ASSERT_EQ(std::system(cmd.c_str()), 0) << "ccx failed; see " << (dir / "ccx.log");
    std::ifstream dat(dir / "beam.dat");
    ASSERT_TRUE(dat) << "no beam.dat in " << dir;
    std::string line;
    double worst = 0.0, largest = 0.0;
    std::size_t read = 0;
    while (std::getline(dat, line)) {
      std::istringstream in(line);
      long node = 0;
      double u[3];
      if (!(in >> node >> u[0] >> u[1] >> u[2]) || node < 1 || node > static_cast<long>(mesh.nodes.size()))
        continue;
      const Eigen::Vector3d ours = sim.q().segment<3>(3 * (node - 1)) - mesh.nodes[static_cast<std::size_t>(node - 1)];
      worst = std::max(worst, (ours - Eigen::Vector3d(u[0], u[1], u[2])).norm());
      largest = std::max(largest, ours.norm());
      ++read;
    }
    ASSERT_EQ(read, mesh.nodes.size());
    std::cout << fmt::format("nu = {}: {} nodes, max |u| = {:.6e} m, max |u - u_ccx| = {:.3e} m\n", nu, read, largest,
                             worst);
    // The issue asks 0.5 %; the same element with the same loads agrees to the solvers' precision (4e-7 measured).
    EXPECT_LT(worst, 1e-5 * largest) << "nu = " << nu;
    std::filesystem::remove_all(dir);
  }
}

} // namespace
} // namespace framesim
