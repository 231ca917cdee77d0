%YAML:1.0

   i$aht: onN4soty5Err0

 orE -1. ]
   :.  