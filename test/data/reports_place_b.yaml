# Object reports in voting order for a robot facing place B (thesis Figure 20).
- {object: fiducial_1, matched: false, confidence: 0.97}
- {object: fire_alarm, matched: true, confidence: 0.93}
- {object: fire_extinguisher, matched: true, confidence: 0.91}
- {object: door, matched: true, confidence: 0.95}
