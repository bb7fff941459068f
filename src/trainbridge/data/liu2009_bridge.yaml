# Simply supported bridge of Liu et al. (2009), section 3 (from their Ref. [17]). SI units.
name: Liu2009-34m
length: 34.0                  # m, span L
mass_per_length: 11400.0      # kg/m, m_b
bending_stiffness: 9.92e+10   # N m2, EI
damping_ratio: 0.02           # modal damping ratio zeta, every mode
