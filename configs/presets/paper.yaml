# The paper's machine (Yalcin & Erol 2015, Table 2), where its values are physically usable.
#
# Taken from Table 2:
#   d = 0.54 m foot spacing (depth)         -> cabinet.foot_half_spacing_x = 0.27
#   beta = 55 deg for the semi-active parts -> damper.angle_deg (also the default)
#   M_c = 67 kg is the whole machine        -> cabinet 27 kg + tub 33 kg + drum 7 kg = 67 kg
# Not usable as a plant, kept only as inputs of the paper's walking index (paper_index.*):
#   k3 = k4 = 250 N/m: would sag about 1 m under a 40 kg tub; the springs keep the
#     realistic stiffness that holds the tub at its design height;
#   n = 5: no real foot-floor friction coefficient (0.3-0.8 is); feet keep mu = 0.5;
#   m_d = 10 kg at r_d = 0.2 m: the laundry of a 7 kg machine, not a lump (17.8 kN at
#     900 rpm); see configs/loads/paper.yaml for the load;
#   x1 = 0.2 m, x2 = 0.34 m: the simulated machine's own geometry is used instead.
cabinet:
  mass: 27.0
  foot_half_spacing_x: 0.27
damper:
  angle_deg: 55.0
