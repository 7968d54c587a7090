? {a: 1}
: 2
latitude_deg: 5
