latitude_deg: 55.75
height_m: 150
