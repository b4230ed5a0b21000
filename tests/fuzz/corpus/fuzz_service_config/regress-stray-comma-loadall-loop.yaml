# irpos-servicÿÿÿýboard:
tion. Every key is oicle below are the defaults.
# Unknown keys are an error (a typo must not be silently ignored). CLD flags overried the file.
# Frames: sours:
 ,ÿÿÿñaiworldn = 