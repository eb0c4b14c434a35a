System_Name: "a\nb"
Coil_List: ["c\nd"]
