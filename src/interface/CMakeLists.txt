# The types that cross the plant/controller boundary: Measurement,
# ReferenceSample, ValveCommand, the status bits, TrueRateInput; and the
# parameter schema every layer declares its keys with.
hydroarc_layer(interface INTERFACE VERIFY)
