latitude_deg: 5
[a]: 1
