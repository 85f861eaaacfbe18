# Validation cases: each folder holds a case file, a check against an
# independent reference (analytic or the paper) and a plot script.
