# The default machine: a 7 kg front-loader with values inside the literature's ranges
# (see ../shared/design/plant.md). Empty: the dataclass defaults in washenv/params/ are
# this preset. Put an override here only with a comment saying why.
{}
