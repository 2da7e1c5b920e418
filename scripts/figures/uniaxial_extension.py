#!/usr/bin/env python3
"""Start-up of homogeneous uniaxial extension for the constitutive models exactly as
src/effects/viscoelastic/constitutive_model.cpp writes them (RK4, numpy only): the first normal
stress difference N1 / G = (tau_xx - tau_yy) / G against the Hencky strain, at the Weissenberg
numbers of the spinnability pulls (Wi = lambda * speed / 4 mm: 2.25 at 0.018 m/s, 12.5 at
0.1 m/s, 22.5 at 0.18 m/s), for the spinnability polymer (lambda = 0.5 s, mu0 = 50 Pa s,
G = 100 Pa) and a few values of each model's parameter.

    scripts/figures/uniaxial_extension.py

Steady bounds (large Hencky strain, Wi > 1/2): Giesekus tau_xx / G ~ (2 Wi - 1) / alpha
(extensional viscosity -> 2 mu0 / alpha at high Wi); Larson tau_xx / G ~ 3 / zeta (independent
of Wi); PTT ~ 2 Wi / epsilon.
"""
import numpy as np

LAMBDA, MU0 = 0.5, 50.0
G = MU0 / LAMBDA


def rate(model, p, tau, L):
    D = 0.5 * (L + L.T)
    conv = L @ tau + tau @ L.T
    if model == "ucm":
        return conv + (2 * MU0 * D - tau) / LAMBDA
    if model == "giesekus":
        return conv + (2 * MU0 * D - tau - p * LAMBDA / MU0 * tau @ tau) / LAMBDA
    if model == "larson":
        nl = 2 * p * LAMBDA / (3 * G) * (D * tau).sum() * (tau + G * np.eye(3))
        return conv + (2 * MU0 * D - tau - nl) / LAMBDA
    if model == "ptt":
        return conv + (2 * MU0 * D - (1 + p * LAMBDA / MU0 * np.trace(tau)) * tau) / LAMBDA
    raise ValueError(model)


def n1_at_strains(model, p, wi, strains, steps_per_unit_strain=2000):
    rate_e = wi / LAMBDA
    L = np.diag([rate_e, -0.5 * rate_e, -0.5 * rate_e])
    tau = np.zeros((3, 3))
    h = 1.0 / (steps_per_unit_strain * rate_e)
    out, k = [], 0
    for s in strains:
        while k < round(s * steps_per_unit_strain):
            k1 = rate(model, p, tau, L)
            k2 = rate(model, p, tau + 0.5 * h * k1, L)
            k3 = rate(model, p, tau + 0.5 * h * k2, L)
            k4 = rate(model, p, tau + h * k3, L)
            tau = tau + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            k += 1
        out.append((tau[0, 0] - tau[1, 1]) / G)
    return out


def main():
    strains = [1, 2, 3, 5, 10]
    cases = [("ucm", 0.0), ("giesekus", 0.3), ("giesekus", 0.5), ("giesekus", 1.0),
             ("larson", 0.05), ("larson", 0.01), ("larson", 0.001), ("ptt", 0.01)]
    print("N1/G at Hencky strain " + ", ".join(map(str, strains)))
    for wi in (2.25, 12.5, 22.5):
        print(f"Wi = {wi}")
        for model, p in cases:
            vals = n1_at_strains(model, p, wi, strains)
            print(f"  {model:9s} {p:<6g} " + " ".join(f"{v:10.1f}" for v in vals))


if __name__ == "__main__":
    main()
