"""BEM data of an ISWEC-sized box hull, written as WAMIT files (optional to run).

The hull is a box of ISWEC's published size, 15 m long (x), 8 m wide (y), 3.2 m draft,
floating in deep sea water (rho = 1025 kg/m^3, g = 9.81 m/s^2). Capytaine 3 solves the
radiation problems of all six rigid-body DoFs (export_to_wamit needs all six) about the
reference point O' and the diffraction problems at every heading, then writes

    iswec_box.1    added mass and damping, PER = -1 (omega = 0), 0 (omega = inf) and finite
    iswec_box.3    excitation per unit wave amplitude, per heading
    iswec_box.hst  hydrostatic stiffness

in WAMIT's normalisation with ULEN = 1 (so the factors are rho and g) and WAMIT's
e^{+i omega t} convention (Capytaine conjugates its own e^{-i omega t} amplitudes on
export). O' is the centre of buoyancy, 1.6 m below the waterline on the centreline
midships (model-spec/specs/iswec-like.toml rotates the hull about it). The centre of mass
given to Capytaine is O' as well, so the weight term -m g (z_G - z_O') that Capytaine
adds to C44 and C55 vanishes: the .hst holds the buoyancy restoring alone (the spec says
so: hst_weight_cog_z = 0). An internal lid at z = -0.3 m removes the irregular
frequencies (the box's first is near 2.2 rad/s, inside the range; with the lid at
-0.05 m a spike of negative heave damping was left at 2.79 rad/s, which the reader
refuses for any hull that uses heave).

Run (about 3 minutes on two cores with 0.5 m panels: 1216 on the hull, 288 on the lid; the output is committed, so running it is optional):

    python3 -m venv /tmp/capy && /tmp/capy/bin/pip install capytaine
    /tmp/capy/bin/python hydro-data/iswec_box.py [--panel 0.5] [--out hydro-data/iswec_box]
"""

import argparse
import time

import numpy as np
import capytaine as cpt
import xarray as xr
from capytaine.io.wamit import export_to_wamit

LENGTH, BEAM, DRAFT = 15.0, 8.0, 3.2
RHO, G = 1025.0, 9.81
REFERENCE = (0.0, 0.0, -DRAFT / 2)  # O': the centre of buoyancy

# >= 40 frequencies in 0.2-3 rad/s, with 0 and infinity for A(0) and A-infinity.
OMEGAS = np.linspace(0.2, 3.0, 41)
# Headings 0-345 deg every 15 deg (the issue asks 0-90 at <= 15 deg): a spread sea
# reaches every direction around its mean.
HEADINGS_DEG = np.arange(0.0, 360.0, 15.0)


def hull(panel):
    """The wetted box, its lid, and a body with six rigid-body DoFs about O'."""
    resolution = tuple(
        max(2, int(2 * np.ceil(d / panel / 2))) for d in (LENGTH, BEAM, DRAFT)
    )
    mesh = cpt.mesh_parallelepiped(
        size=(LENGTH, BEAM, DRAFT),
        center=(0.0, 0.0, -DRAFT / 2),
        resolution=resolution,
        missing_sides={"top"},
        reflection_symmetry=True,
        name="iswec_box",
    )
    lid = mesh.generate_lid(z=-0.3)
    body = cpt.FloatingBody(
        mesh=mesh,
        lid_mesh=lid,
        dofs=cpt.rigid_body_dofs(rotation_center=REFERENCE),
        center_of_mass=REFERENCE,
        name="iswec_box",
    )
    return body


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--panel", type=float, default=0.5, help="panel size, m")
    parser.add_argument("--out", default="hydro-data/iswec_box", help="output stem")
    args = parser.parse_args()

    body = hull(args.panel)
    body.inertia_matrix = body.compute_rigid_body_inertia(rho=RHO)
    body.hydrostatic_stiffness = body.compute_hydrostatic_stiffness(rho=RHO, g=G)
    print(f"{body.mesh.nb_faces} panels (+ {body.lid_mesh.nb_faces} on the lid)")

    test_matrix = xr.Dataset(
        coords={
            "omega": np.concatenate(([0.0], OMEGAS, [np.inf])),
            "wave_direction": np.radians(HEADINGS_DEG),
            "radiating_dof": list(body.dofs),
            "water_depth": np.inf,
            "rho": RHO,
            "g": G,
        }
    )
    start = time.time()
    dataset = cpt.BEMSolver().fill_dataset(test_matrix, body)
    print(f"solved in {time.time() - start:.0f} s")
    export_to_wamit(dataset, args.out, exports=("1", "3", "hst"))
    print(f"wrote {args.out}.1, .3, .hst")


if __name__ == "__main__":
    main()
