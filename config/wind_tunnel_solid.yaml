# Small solid (flat circular) model canopy held in a wind tunnel: the case of Purvis (1981)
# Fig. 5 (infinite-mass, nonporous model parachute; experiment of Klimas & Rogers, J. Aircraft
# 14, 1977). The paper prints no model dimensions; the values below are those of a typical
# 0.6 m model canopy, each with its reasoning. Nondimensional groups at 15 m/s:
# mu = 3.46, eta_L = 0.27, L0 = 2, kappa = 462 (lines stretch about 0.4 % when steady).
inflation_node:
  ros__parameters:
    canopy:
      # flat circular model of nominal diameter D0 = 0.6 m: radial s = D0 / 2
      radial_length: 0.3
      # 40 g/m^2 ripstop nylon over pi (0.3 m)^2 = 0.28 m^2 is 11 g; hem and tapes ~4 g
      mass: 0.015
      # solid cloth (low-permeability ripstop)
      porosity: 0.0
      # mouth gathered to about D0 / 10 at line stretch (R0 = 0.1)
      initial_radius: 0.03
      # canopy and captured air start at tunnel speed: no relative motion (Fig. 5 case)
      initial_speed_ratio: 1.0
    lines:
      # one line per gore, 12 gores
      count: 12
      # line length equal to D0, the usual design rule (L0 = S_LL0 / s = 2)
      unstretched_length: 0.6
      # 100 lb (445 N) braided nylon cord breaking at ~30 % strain: E*A ~ 1.5 kN
      stiffness: 1500.0
      # 12 lines x 0.6 m x 0.55 g/m
      mass: 0.004
    forebody:
      # the model is tethered to the tunnel balance: infinite forebody mass
      mass: .inf
      # tunnel speed
      initial_speed: 15.0
      # horizontal tunnel: gravity normal to the flow (G = 0)
      gravity_angle: 1.5707963267948966
    # sea-level standard atmosphere
    air_density: 1.225
    gravity: 9.80665
