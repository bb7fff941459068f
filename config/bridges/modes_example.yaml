# Imported modes: the paper's 34 m bridge as an FE program would export it, six
# mass-normalised modes sampled every 0.5 m (written by trainbridge.imported.write_modes_file
# from the analytic span; the tests check that it reproduces the analytic results).
# The NetCDF format (variables x, mode_shape, frequency, damping_ratio, mass_per_length)
# is described in docs/model.md, "Bridge files".
model: modes
name: Liu2009-34m-imported
file: modes_example.nc        # relative to this file
frequency_range: liu2009      # as the paper's bridge file (30 Hz)
# damping: taken from the file's damping_ratio (2 % in every mode) unless given here
