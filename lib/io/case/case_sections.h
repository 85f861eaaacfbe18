#pragma once
// Internal to the case reader, not installed: one reader per section of a case file, called
// in file order by ReadCase (lib/io/case_reader.cpp). Each takes the document's root table
// and what the sections before it produced (the parts, the bore, the bands), checks its keys
// and values and fills in its defaults; lib/io/case_reader.h lists those defaults.

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "lib/io/case/case_table.h"
#include "lib/io/case_checks.h"
#include "lib/io/case_spec.h"

namespace shotdyn::case_reading {

// run.cpp: [run] and [initial]
[[nodiscard]] Table RunTable(const Table& root);
/// run.shot_model, t_end, stop_at_shot_exit, after_exit and solver, against `solver_names`.
[[nodiscard]] RunSpec ReadRun(const Table& run, const std::vector<std::string>& solver_names);
/// run.spin_reference (a node reference), else the first part.
void ReadSpinReference(const Table& run, const std::vector<PartSpec>& parts, RunSpec& spec);
[[nodiscard]] InitialSpec ReadInitial(const Table& root);

// solver.cpp: [solver], with run.wall_clock_limit
[[nodiscard]] SolverOptions ReadSolverOptions(const Table& root, const Table& run);

// parts.cpp: [[part]] (material, sections, bow, damping) and node references into the parts
inline const std::vector<std::string_view> kNodeRefKeys = {"part", "node", "x"};
[[nodiscard]] std::vector<std::string_view> NodeRefKeysPlus(std::initializer_list<std::string_view> more);
[[nodiscard]] std::vector<PartSpec> ReadParts(const Table& root);
/// `[part.material]` (and `[barrel.material]`): E, rho, and nu or G.
[[nodiscard]] MaterialSpec ReadMaterial(const Table& t);
[[nodiscard]] NodeRef ReadNodeRef(const Table& t, const std::vector<PartSpec>& parts);
/// The part named at `key`, the first part when the key is absent.
[[nodiscard]] const PartSpec& PartOrFirst(const Table& t, std::string_view key, const std::vector<PartSpec>& parts);
/// The part named at `key`, which is required.
[[nodiscard]] const PartSpec& RequiredPart(const Table& t, std::string_view key, const std::vector<PartSpec>& parts);

// bore.cpp: [bore] (profile, motion) and [bore.rifling]
/// The bore; BoreSpec{} (present = false) without a [bore] table.
[[nodiscard]] BoreSpec ReadBore(const Table& root, const fs::path& case_dir);
[[nodiscard]] RiflingSpec ReadRifling(const Table& root, const std::vector<BandSpec>& bands);

// barrel.cpp: [barrel] (sections, material, profile, breech, bearings, recoil, damping)
/// The barrel; BarrelSpec{} (present = false) without a [barrel] table. Sets bore.radius_m
/// from the barrel's inner diameter (constant from origin_x to muzzle_x).
[[nodiscard]] BarrelSpec ReadBarrel(const Table& root, BoreSpec& bore, const fs::path& case_dir);
/// A band wider than the barrel's bore (contact radius > 1.01 × bore radius) fails at barrel.sections.
void CheckBarrelAgainstBands(const Table& root, const BarrelSpec& barrel, const BoreSpec& bore,
                             const std::vector<BandSpec>& bands);

// bands.cpp: [[band]]
[[nodiscard]] std::vector<BandSpec> ReadBands(const Table& root, const std::vector<PartSpec>& parts,
                                              const BoreSpec& bore);

// loads.cpp: [pressure], [[distributed_force]], [[interface]], [[user_load]], [gravity],
// [[pin]], [[spin_drive]], [[nodal_force]]
[[nodiscard]] PressureSpec ReadPressure(const Table& root, const std::vector<PartSpec>& parts, const BoreSpec& bore,
                                        const fs::path& case_dir);
[[nodiscard]] std::vector<DistributedForceSpec> ReadDistributedForces(const Table& root,
                                                                      const std::vector<PartSpec>& parts);
[[nodiscard]] std::vector<InterfaceSpec> ReadInterfaces(const Table& root, const std::vector<PartSpec>& parts,
                                                        RunSpec::ShotModel shot_model);
[[nodiscard]] std::vector<UserLoadSpec> ReadUserLoads(const Table& root);
[[nodiscard]] GravitySpec ReadGravity(const Table& root);
[[nodiscard]] std::vector<PinSpec> ReadPins(const Table& root, const std::vector<PartSpec>& parts);
[[nodiscard]] std::vector<SpinDriveSpec> ReadSpinDrives(const Table& root, const std::vector<PartSpec>& parts);
[[nodiscard]] std::vector<NodalForceSpec> ReadNodalForces(const Table& root, const std::vector<PartSpec>& parts);

// output.cpp: [output]
[[nodiscard]] OutputSpec ReadOutput(const Table& root, const std::vector<PartSpec>& parts, double t_end_s);

// sensitivity.cpp: [sensitivity]
[[nodiscard]] SensitivitySpec ReadSensitivity(const Table& root);

}  // namespace shotdyn::case_reading
