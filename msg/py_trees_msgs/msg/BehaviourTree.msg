Header header
Behaviour[] behaviours