"""Parameter files shipped with scanblock: the template torso
(``torso_average.json.gz``, :func:`landmarks.torso_template.template_torso`)."""
