# The same imported modes as modes_example.yaml, in the CSV variant: columns x (m),
# mode_1 ... mode_6 (mass-normalised shapes) and mass_per_length (kg/m, lets the
# normalisation be checked); frequencies (Hz) and damping are given here.
model: modes
name: Liu2009-34m-imported-csv
file: modes_example.csv
frequencies: [4.00834831, 16.03339325, 36.07513482, 64.13357301, 100.20870783, 144.30053927]
damping: 0.02
spans: [34.0]
frequency_range: liu2009
