# ETR500Y high-speed train, Liu et al. (2009), Table 1 and section 3.
# SI units throughout. Table 1 prints stiffness in kN/m and damping in kN s/m; the values are
# read in N/m and N s/m (docs/reproduction.md §1: only that reading reproduces the paper's
# f_vc = 0.49 Hz and f_vb = 4.06 Hz).
# Axle geometry is not in the paper (docs/reproduction.md §9): locomotive bogie pivots 11.45 m,
# wheelbases 3.0 m from public ETR 500 data; passenger-car pivots 19.0 m assumed (typical of a
# 26 m coach). Bogies sit symmetrically in the car length.
name: ETR500Y
description: Italian ETR500Y high-speed train, locomotive + 8 passenger cars + locomotive
reference: Liu, Reynders, De Roeck, Lombaert (2009), J. Sound Vib., Table 1
g: 9.8                        # m s-2, gravitational acceleration (docs/reproduction.md §2)
reference_vehicle: passenger_car   # its length is d in eq. (12), its bogie f_vb is kappa's f_v
vehicles:
  locomotive:
    length: 19.7              # m, carriage length
    bogie_pivot_distance: 11.45   # m, distance between bogie centres
    bogie_wheelbase: 3.0      # m, distance between the two wheelsets of a bogie
    car_body_mass: 55976.0    # kg, M2
    bogie_mass: 3896.0        # kg, M1
    wheelset_mass: 2059.0     # kg, Mw
    primary_stiffness: 1792200.0    # N/m, Kv (per wheelset)
    primary_damping: 15250.0        # N s/m, Cv
    secondary_stiffness: 472060.0   # N/m, Kvv (per bogie)
    secondary_damping: 36250.0      # N s/m, Cvv
  passenger_car:
    length: 26.1
    bogie_pivot_distance: 19.0
    bogie_wheelbase: 3.0
    car_body_mass: 34231.0
    bogie_mass: 2760.0
    wheelset_mass: 1583.0
    primary_stiffness: 808740.0
    primary_damping: 7500.0
    secondary_stiffness: 180554.0
    secondary_damping: 16250.0
formation: [locomotive, passenger_car, passenger_car, passenger_car, passenger_car,
            passenger_car, passenger_car, passenger_car, passenger_car, locomotive]
