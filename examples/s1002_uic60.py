#!/usr/bin/env python3
"""The README's S1002/UIC60 figures from Python (wheelset_kin and matplotlib).

S1002 wheel on UIC60 (60E1) rail at 1:40, gauge 1435 mm, flange-back 1360 mm, r0 = 460 mm:
  contact_functions.png  delta r (rolling wheelset and EN 15302), contact angles, roll and the
                         contact position on the wheel over the lateral displacement y;
  delta_r.png            the EN 15302 delta r with its contact jumps;
  backbone.png           the wavelength L(A) of the nonlinear orbits and the equivalent
                         conicity by every method against the amplitude A.
It prints the centred contact, the backbone and the conicity table (the README's numbers).

  PYTHONPATH=build/python python3 examples/s1002_uic60.py --out out/python [--profiles profiles]
"""

import argparse
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import wheelset_kin as wk  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/python", help="folder of the figures")
    parser.add_argument("--profiles", default=str(HERE.parent / "profiles"),
                        help="folder of S1002.csv and UIC60.csv")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    profiles = pathlib.Path(args.profiles)

    # The pair on the track (SI units throughout: metres, radians).
    wheel = wk.read_profile(str(profiles / "S1002.csv"), kind="wheel")
    rail = wk.read_profile(str(profiles / "UIC60.csv"), kind="rail")
    track = wk.Track(wheel, rail, wk.TrackSetup(gauge=1.435, rail_inclination=1 / 40))
    contact = wk.centred_contact(track)
    geometry = contact.geometry()
    linear = wk.linear_kinematics(geometry)
    print(f"centred contact: r = {contact.rolling_radius * 1e3:.4f} mm, "
          f"d = {contact.semi_gauge * 1e3:.4f} mm, h = {contact.conicity:.6f}")
    print(f"linear: alpha/omega = {linear['frequency_ratio']:.6f}, "
          f"L0 = {linear['wavelength']:.3f} m")

    # Contact functions of the rolling wheelset and the EN 15302 delta r (independent wheels).
    table = wk.ContactFunctions(track, contact).table(y_max=0.010, step=1e-5)
    en15302 = wk.delta_r(track, y_max=0.010, step=1e-4)
    y = table["lateral"] * 1e3
    fig, ax = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    ax[0, 0].plot(y, table["delta_r"] * 1e3, label="rolling wheelset")
    ax[0, 0].plot(en15302["y"] * 1e3, en15302["delta_r"] * 1e3, "--", label="EN 15302")
    ax[0, 0].set_ylabel("delta r [mm]")
    ax[0, 0].legend()
    for k, side in enumerate(("left", "right")):
        ax[0, 1].plot(y, np.degrees(table["contact_angle"][:, k]), label=side)
        ax[1, 1].plot(y, table["wheel_s"][:, k] * 1e3, label=side)
    ax[0, 1].set_ylabel("contact angle [deg]")
    ax[0, 1].legend()
    ax[1, 0].plot(y, table["roll"] * 1e3)
    ax[1, 0].set_ylabel("roll [mrad]")
    ax[1, 1].set_ylabel("contact on the wheel s [mm]")
    ax[1, 1].legend()
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    for a in ax[1]:
        a.set_xlabel("lateral displacement y [mm] (toward the right rail)")
    fig.suptitle("S1002 / UIC60 1:40: contact functions")
    fig.tight_layout()
    fig.savefig(out / "contact_functions.png", dpi=120)
    plt.close(fig)
    for j in table["jumps"]:
        print(f"  jump at y = {j['lateral'] * 1e3:+.4f} mm, {j['side']} wheel: "
              f"s {j['from_wheel_s'] * 1e3:+.3f} -> {j['to_wheel_s'] * 1e3:+.3f} mm")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(en15302["y"] * 1e3, en15302["delta_r"] * 1e3)
    for j in en15302["jumps"]:
        ax.axvline(j["lateral"] * 1e3, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("y [mm]")
    ax.set_ylabel("delta r = r_right - r_left [mm]")
    ax.set_title("S1002 / UIC60 1:40: EN 15302 delta r (jumps dotted)")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "delta_r.png", dpi=120)
    plt.close(fig)

    # The backbone (CVODE orbits through the jumps) and the conicity by every method.
    amplitudes = np.array([0.5, 1, 2, 3, 4, 5, 6]) * 1e-3
    backbone = wk.backbone(geometry, amplitudes)
    conicity_amplitudes = np.arange(1, 8) * 1e-3
    conicity = wk.equivalent_conicity(en15302["y"], en15302["delta_r"], conicity_amplitudes)
    print("   A [mm]    Omega/w       L [m]   tan ge  jumps")
    for i, a in enumerate(amplitudes):
        print(f"  {a * 1e3:7.2f}  {backbone['frequency_ratio'][i]:9.6f}  "
              f"{backbone['wavelength'][i]:10.4f}  {backbone['equivalent_conicity'][i]:7.4f}  "
              f"{backbone['jumps'][i]:5d}")
    print("   A [mm] EN15302 nonlin   regression   harmonic")
    for i, a in enumerate(conicity_amplitudes):
        print(f"  {a * 1e3:7.1f}  {conicity['nonlinear'][i]:13.4f}  "
              f"{conicity['regression'][i]:11.4f}  {conicity['harmonic'][i]:9.4f}")

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    ok = backbone["ok"]
    ax[0].plot(amplitudes[ok] * 1e3, backbone["wavelength"][ok], "o-", label="exact 3D (CVODE)")
    ax[0].axhline(linear["wavelength"], color="grey", ls="--", label="linear, eq. (8)")
    ax[0].axhline(linear["klingel_wavelength"], color="grey", ls=":", label="Klingel")
    ax[0].set_xlabel("lateral amplitude A [mm]")
    ax[0].set_ylabel("wavelength L [m]")
    ax[0].legend()
    ax[1].plot(conicity_amplitudes * 1e3, conicity["nonlinear"], "o-", label="EN 15302 nonlinear")
    ax[1].plot(conicity_amplitudes * 1e3, conicity["regression"], "s-", label="regression")
    ax[1].plot(conicity_amplitudes * 1e3, conicity["harmonic"], "^-", label="harmonic")
    ax[1].plot(amplitudes[ok] * 1e3, backbone["equivalent_conicity"][ok], "kx-",
               label="exact 3D: 4 pi^2 r d / L^2")
    ax[1].set_xlabel("lateral amplitude A [mm]")
    ax[1].set_ylabel("equivalent conicity tan(gamma_e)")
    ax[1].legend()
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.suptitle("S1002 / UIC60 1:40: backbone")
    fig.tight_layout()
    fig.savefig(out / "backbone.png", dpi=120)
    plt.close(fig)

    # The figures' numbers must be finite where the orbits closed (the smoke test relies on it).
    assert math.isfinite(linear["frequency_ratio"]) and ok.any()
    print(f"wrote {out / 'contact_functions.png'}, {out / 'delta_r.png'}, {out / 'backbone.png'}")


if __name__ == "__main__":
    main()
