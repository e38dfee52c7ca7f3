# Placeholder until the service lands (issue 5).
