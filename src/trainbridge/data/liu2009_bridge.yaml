# Simply supported bridge of Liu et al. (2009), section 3 (from their Ref. [17]). SI units.
name: Liu2009-34m
length: 34.0                  # m, span L
mass_per_length: 11400.0      # kg/m, m_b
bending_stiffness: 9.92e+10   # N m2, EI
damping_ratio: 0.02           # modal damping ratio zeta, every mode
# deck acceleration up to max(30 Hz, 1.5 f1) = 30 Hz, as the paper reads EN 1991-2 in its
# section 3.1 (docs/reproduction.md §4); 'en1991-2' (the default) also takes f3 = 36 Hz
frequency_range: liu2009
