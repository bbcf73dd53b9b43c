# Dempster-Shafer masses per object type and class (Siemiatkowska et al. Eq. 10-13), written by
# learn_masses. incidence[object][k] = a_i^k, the fraction of the training places of class k in which the
# object was seen; s_i = mean over the classes (Eq. 10); a - s > 0 gives m_h = a - s (Eq. 11-12), else
# m_nh = s - a (Eq. 13); m_uh = 1 - m_h - m_nh. With discount_n0 > 0 the masses of an object seen in n
# places are discounted by n / (n + discount_n0) (not in the paper). Object types absent here give no
# evidence.
format: semantic_places/ds_masses
format_version: 1
source: "generated worlds, seeds 1000..1029, style built-in, furniture objects bench,counter,desk"
discount_n0: 0
classes: [corridor, office, kitchen, toilet, lab, meeting, printer, stairs]
# Training places (rooms) per class.
places: {corridor: 30, office: 1413, kitchen: 90, toilet: 66, lab: 594, meeting: 90, printer: 6, stairs: 45}
# a_i^k per object, in the order of classes.
incidence:
  bench: [0, 0, 0, 0, 0.922559, 0, 0, 0]
  cabinet: [1, 0, 0, 0, 0, 0, 0, 0]
  coffee_machine: [0, 0, 0.766667, 0, 0, 0, 0, 0]
  counter: [0, 0, 0.9, 0, 0, 0, 0, 0]
  desk: [0, 0.958245, 0, 0, 0, 0, 0, 0]
  fire_extinguisher: [0.966667, 0, 0, 0, 0.306397, 0, 0, 0]
  fridge: [0, 0, 0.855556, 0, 0, 0, 0, 0]
  laptop: [0, 0.482661, 0, 0, 0, 0.8, 0, 0]
  microwave: [0, 0, 0.455556, 0, 0, 0, 0, 0]
  monitor: [0, 0.949045, 0, 0, 0.915825, 0, 0, 0]
  oscilloscope: [0, 0, 0, 0, 0.575758, 0, 0, 0]
  person: [0.533333, 0.447275, 0.422222, 0.5, 0.43266, 0.522222, 0.5, 0.555556]
  plant: [0.733333, 0.239915, 0, 0, 0, 0, 0, 0]
  printer: [0, 0, 0, 0, 0, 0, 1, 0]
  projector: [0, 0, 0, 0, 0, 0.777778, 0, 0]
  screen: [0, 0, 0, 0, 0, 0.111111, 0, 0]
  shelf: [1, 0, 0, 0, 0, 0, 0, 0]
  sink: [0, 0, 0.9, 0, 0, 0, 0, 0]
  toilet: [0, 0, 0, 1, 0, 0, 0, 0]
  washbasin: [0, 0, 0, 1, 0, 0, 0, 0]
  whiteboard: [0, 0, 0, 0, 0, 0.677778, 0, 0]
# Places (over all classes) that contained each object.
support:
  bench: 548
  cabinet: 30
  coffee_machine: 69
  counter: 81
  desk: 1354
  fire_extinguisher: 211
  fridge: 77
  laptop: 754
  microwave: 41
  monitor: 1885
  oscilloscope: 342
  person: 1051
  plant: 361
  printer: 6
  projector: 70
  screen: 10
  shelf: 30
  sink: 81
  toilet: 66
  washbasin: 66
  whiteboard: 61
# [m_h, m_nh, m_uh] per object and class.
masses:
  bench:
    corridor: [0, 0.11532, 0.88468]
    office: [0, 0.11532, 0.88468]
    kitchen: [0, 0.11532, 0.88468]
    toilet: [0, 0.11532, 0.88468]
    lab: [0.807239, 0, 0.192761]
    meeting: [0, 0.11532, 0.88468]
    printer: [0, 0.11532, 0.88468]
    stairs: [0, 0.11532, 0.88468]
  cabinet:
    corridor: [0.875, 0, 0.125]
    office: [0, 0.125, 0.875]
    kitchen: [0, 0.125, 0.875]
    toilet: [0, 0.125, 0.875]
    lab: [0, 0.125, 0.875]
    meeting: [0, 0.125, 0.875]
    printer: [0, 0.125, 0.875]
    stairs: [0, 0.125, 0.875]
  coffee_machine:
    corridor: [0, 0.0958333, 0.904167]
    office: [0, 0.0958333, 0.904167]
    kitchen: [0.670833, 0, 0.329167]
    toilet: [0, 0.0958333, 0.904167]
    lab: [0, 0.0958333, 0.904167]
    meeting: [0, 0.0958333, 0.904167]
    printer: [0, 0.0958333, 0.904167]
    stairs: [0, 0.0958333, 0.904167]
  counter:
    corridor: [0, 0.1125, 0.8875]
    office: [0, 0.1125, 0.8875]
    kitchen: [0.7875, 0, 0.2125]
    toilet: [0, 0.1125, 0.8875]
    lab: [0, 0.1125, 0.8875]
    meeting: [0, 0.1125, 0.8875]
    printer: [0, 0.1125, 0.8875]
    stairs: [0, 0.1125, 0.8875]
  desk:
    corridor: [0, 0.119781, 0.880219]
    office: [0.838464, 0, 0.161536]
    kitchen: [0, 0.119781, 0.880219]
    toilet: [0, 0.119781, 0.880219]
    lab: [0, 0.119781, 0.880219]
    meeting: [0, 0.119781, 0.880219]
    printer: [0, 0.119781, 0.880219]
    stairs: [0, 0.119781, 0.880219]
  fire_extinguisher:
    corridor: [0.807534, 0, 0.192466]
    office: [0, 0.159133, 0.840867]
    kitchen: [0, 0.159133, 0.840867]
    toilet: [0, 0.159133, 0.840867]
    lab: [0.147264, 0, 0.852736]
    meeting: [0, 0.159133, 0.840867]
    printer: [0, 0.159133, 0.840867]
    stairs: [0, 0.159133, 0.840867]
  fridge:
    corridor: [0, 0.106944, 0.893056]
    office: [0, 0.106944, 0.893056]
    kitchen: [0.748611, 0, 0.251389]
    toilet: [0, 0.106944, 0.893056]
    lab: [0, 0.106944, 0.893056]
    meeting: [0, 0.106944, 0.893056]
    printer: [0, 0.106944, 0.893056]
    stairs: [0, 0.106944, 0.893056]
  laptop:
    corridor: [0, 0.160333, 0.839667]
    office: [0.322328, 0, 0.677672]
    kitchen: [0, 0.160333, 0.839667]
    toilet: [0, 0.160333, 0.839667]
    lab: [0, 0.160333, 0.839667]
    meeting: [0.639667, 0, 0.360333]
    printer: [0, 0.160333, 0.839667]
    stairs: [0, 0.160333, 0.839667]
  microwave:
    corridor: [0, 0.0569444, 0.943056]
    office: [0, 0.0569444, 0.943056]
    kitchen: [0.398611, 0, 0.601389]
    toilet: [0, 0.0569444, 0.943056]
    lab: [0, 0.0569444, 0.943056]
    meeting: [0, 0.0569444, 0.943056]
    printer: [0, 0.0569444, 0.943056]
    stairs: [0, 0.0569444, 0.943056]
  monitor:
    corridor: [0, 0.233109, 0.766891]
    office: [0.715936, 0, 0.284064]
    kitchen: [0, 0.233109, 0.766891]
    toilet: [0, 0.233109, 0.766891]
    lab: [0.682716, 0, 0.317284]
    meeting: [0, 0.233109, 0.766891]
    printer: [0, 0.233109, 0.766891]
    stairs: [0, 0.233109, 0.766891]
  oscilloscope:
    corridor: [0, 0.0719697, 0.92803]
    office: [0, 0.0719697, 0.92803]
    kitchen: [0, 0.0719697, 0.92803]
    toilet: [0, 0.0719697, 0.92803]
    lab: [0.503788, 0, 0.496212]
    meeting: [0, 0.0719697, 0.92803]
    printer: [0, 0.0719697, 0.92803]
    stairs: [0, 0.0719697, 0.92803]
  person:
    corridor: [0.0441748, 0, 0.955825]
    office: [0, 0.0418833, 0.958117]
    kitchen: [0, 0.0669363, 0.933064]
    toilet: [0.0108414, 0, 0.989159]
    lab: [0, 0.0564986, 0.943501]
    meeting: [0.0330637, 0, 0.966936]
    printer: [0.0108414, 0, 0.989159]
    stairs: [0.066397, 0, 0.933603]
  plant:
    corridor: [0.611677, 0, 0.388323]
    office: [0.118259, 0, 0.881741]
    kitchen: [0, 0.121656, 0.878344]
    toilet: [0, 0.121656, 0.878344]
    lab: [0, 0.121656, 0.878344]
    meeting: [0, 0.121656, 0.878344]
    printer: [0, 0.121656, 0.878344]
    stairs: [0, 0.121656, 0.878344]
  printer:
    corridor: [0, 0.125, 0.875]
    office: [0, 0.125, 0.875]
    kitchen: [0, 0.125, 0.875]
    toilet: [0, 0.125, 0.875]
    lab: [0, 0.125, 0.875]
    meeting: [0, 0.125, 0.875]
    printer: [0.875, 0, 0.125]
    stairs: [0, 0.125, 0.875]
  projector:
    corridor: [0, 0.0972222, 0.902778]
    office: [0, 0.0972222, 0.902778]
    kitchen: [0, 0.0972222, 0.902778]
    toilet: [0, 0.0972222, 0.902778]
    lab: [0, 0.0972222, 0.902778]
    meeting: [0.680556, 0, 0.319444]
    printer: [0, 0.0972222, 0.902778]
    stairs: [0, 0.0972222, 0.902778]
  screen:
    corridor: [0, 0.0138889, 0.986111]
    office: [0, 0.0138889, 0.986111]
    kitchen: [0, 0.0138889, 0.986111]
    toilet: [0, 0.0138889, 0.986111]
    lab: [0, 0.0138889, 0.986111]
    meeting: [0.0972222, 0, 0.902778]
    printer: [0, 0.0138889, 0.986111]
    stairs: [0, 0.0138889, 0.986111]
  shelf:
    corridor: [0.875, 0, 0.125]
    office: [0, 0.125, 0.875]
    kitchen: [0, 0.125, 0.875]
    toilet: [0, 0.125, 0.875]
    lab: [0, 0.125, 0.875]
    meeting: [0, 0.125, 0.875]
    printer: [0, 0.125, 0.875]
    stairs: [0, 0.125, 0.875]
  sink:
    corridor: [0, 0.1125, 0.8875]
    office: [0, 0.1125, 0.8875]
    kitchen: [0.7875, 0, 0.2125]
    toilet: [0, 0.1125, 0.8875]
    lab: [0, 0.1125, 0.8875]
    meeting: [0, 0.1125, 0.8875]
    printer: [0, 0.1125, 0.8875]
    stairs: [0, 0.1125, 0.8875]
  toilet:
    corridor: [0, 0.125, 0.875]
    office: [0, 0.125, 0.875]
    kitchen: [0, 0.125, 0.875]
    toilet: [0.875, 0, 0.125]
    lab: [0, 0.125, 0.875]
    meeting: [0, 0.125, 0.875]
    printer: [0, 0.125, 0.875]
    stairs: [0, 0.125, 0.875]
  washbasin:
    corridor: [0, 0.125, 0.875]
    office: [0, 0.125, 0.875]
    kitchen: [0, 0.125, 0.875]
    toilet: [0.875, 0, 0.125]
    lab: [0, 0.125, 0.875]
    meeting: [0, 0.125, 0.875]
    printer: [0, 0.125, 0.875]
    stairs: [0, 0.125, 0.875]
  whiteboard:
    corridor: [0, 0.0847222, 0.915278]
    office: [0, 0.0847222, 0.915278]
    kitchen: [0, 0.0847222, 0.915278]
    toilet: [0, 0.0847222, 0.915278]
    lab: [0, 0.0847222, 0.915278]
    meeting: [0.593056, 0, 0.406944]
    printer: [0, 0.0847222, 0.915278]
    stairs: [0, 0.0847222, 0.915278]
# Our addition: masses from the room's floor area (Eq. 10-13 with each bin as a pseudo-object), learned over
# the room classes in places (corridor excluded: vacuous). Bins [0, e0), [e0, e1), ..., [e_last, inf) m^2.
room_area:
  edges: [32]
  places: {kitchen: 90, lab: 594, meeting: 90, office: 1413, printer: 6, stairs: 45, toilet: 66}
  incidence:
    - [0, 1, 0.966667, 1, 0.579125, 0.688889, 1, 1]
    - [0, 0, 0.0333333, 0, 0.420875, 0.311111, 0, 0]
  masses:
    - {corridor: [0, 0, 1], office: [0.109331, 0, 0.890669], kitchen: [0.0759981, 0, 0.924002], toilet: [0.109331, 0, 0.890669], lab: [0, 0.311544, 0.688456], meeting: [0, 0.20178, 0.79822], printer: [0.109331, 0, 0.890669], stairs: [0.109331, 0, 0.890669]}
    - {corridor: [0, 0, 1], office: [0, 0.109331, 0.890669], kitchen: [0, 0.0759981, 0.924002], toilet: [0, 0.109331, 0.890669], lab: [0.311544, 0, 0.688456], meeting: [0.20178, 0, 0.79822], printer: [0, 0.109331, 0.890669], stairs: [0, 0.109331, 0.890669]}
